#include "dr_strategy/sim/primitive_renderer.hpp"

#include <GL/osmesa.h>

#include <cmath>
#include <stdexcept>

#include "dr_strategy/sim/gl_context.hpp"

namespace drs::sim {

namespace {

constexpr int kCylinderSegments = 16;
constexpr int kSphereSlices = 12, kSphereStacks = 8;

void drawBox(const Eigen::Vector3d& size) {
  const double x = size.x() / 2, y = size.y() / 2, z = size.z() / 2;
  glBegin(GL_QUADS);
  glNormal3d(0, 0, 1);  glVertex3d(-x, -y, z); glVertex3d(x, -y, z); glVertex3d(x, y, z); glVertex3d(-x, y, z);
  glNormal3d(0, 0, -1); glVertex3d(-x, y, -z); glVertex3d(x, y, -z); glVertex3d(x, -y, -z); glVertex3d(-x, -y, -z);
  glNormal3d(1, 0, 0);  glVertex3d(x, -y, -z); glVertex3d(x, y, -z); glVertex3d(x, y, z); glVertex3d(x, -y, z);
  glNormal3d(-1, 0, 0); glVertex3d(-x, y, -z); glVertex3d(-x, -y, -z); glVertex3d(-x, -y, z); glVertex3d(-x, y, z);
  glNormal3d(0, 1, 0);  glVertex3d(x, y, -z); glVertex3d(-x, y, -z); glVertex3d(-x, y, z); glVertex3d(x, y, z);
  glNormal3d(0, -1, 0); glVertex3d(-x, -y, -z); glVertex3d(x, -y, -z); glVertex3d(x, -y, z); glVertex3d(-x, -y, z);
  glEnd();
}

void drawCylinder(double r, double len) {
  const double h = len / 2;
  glBegin(GL_QUAD_STRIP);
  for (int i = 0; i <= kCylinderSegments; ++i) {
    const double a = 2 * M_PI * i / kCylinderSegments, c = std::cos(a), s = std::sin(a);
    glNormal3d(c, s, 0);
    glVertex3d(r * c, r * s, h);
    glVertex3d(r * c, r * s, -h);
  }
  glEnd();
  for (int side = -1; side <= 1; side += 2) {
    glBegin(GL_TRIANGLE_FAN);
    glNormal3d(0, 0, side);
    glVertex3d(0, 0, side * h);
    for (int i = 0; i <= kCylinderSegments; ++i) {
      const double a = side * 2 * M_PI * i / kCylinderSegments;
      glVertex3d(r * std::cos(a), r * std::sin(a), side * h);
    }
    glEnd();
  }
}

void drawSphere(double r) {
  for (int i = 0; i < kSphereStacks; ++i) {
    const double t0 = M_PI * i / kSphereStacks - M_PI / 2, t1 = M_PI * (i + 1) / kSphereStacks - M_PI / 2;
    glBegin(GL_QUAD_STRIP);
    for (int j = 0; j <= kSphereSlices; ++j) {
      const double p = 2 * M_PI * j / kSphereSlices;
      for (double t : {t1, t0}) {
        const double x = std::cos(t) * std::cos(p), y = std::cos(t) * std::sin(p), z = std::sin(t);
        glNormal3d(x, y, z);
        glVertex3d(r * x, r * y, r * z);
      }
    }
    glEnd();
  }
}

void loadPose(const Eigen::Isometry3d& t) {
  Eigen::Matrix4d m = t.matrix();
  glMultMatrixd(m.data());  // column-major, as GL expects
}

}  // namespace

PrimitiveRenderer::PrimitiveRenderer(int width, int height, Color clear)
    : ctx_(std::make_unique<GlContext>(width, height)), clear_(clear) {
  ctx_->makeCurrent();
  glViewport(0, 0, width, height);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDisable(GL_DITHER);
  glEnable(GL_CULL_FACE);
  glCullFace(GL_BACK);
  glShadeModel(GL_SMOOTH);
  glEnable(GL_LIGHTING);
  glEnable(GL_LIGHT0);
  glEnable(GL_COLOR_MATERIAL);
  glColorMaterial(GL_FRONT, GL_AMBIENT_AND_DIFFUSE);
  const float ambient[] = {0.45f, 0.45f, 0.45f, 1.0f};
  const float diffuse[] = {0.65f, 0.65f, 0.65f, 1.0f};
  const float black[] = {0, 0, 0, 1};
  glLightModelfv(GL_LIGHT_MODEL_AMBIENT, black);
  glLightfv(GL_LIGHT0, GL_AMBIENT, ambient);
  glLightfv(GL_LIGHT0, GL_DIFFUSE, diffuse);
  glLightfv(GL_LIGHT0, GL_SPECULAR, black);
}

PrimitiveRenderer::~PrimitiveRenderer() {
  ctx_->makeCurrent();
  for (unsigned l : lists_) glDeleteLists(l, 1);
}

int PrimitiveRenderer::width() const { return ctx_->width(); }
int PrimitiveRenderer::height() const { return ctx_->height(); }

int PrimitiveRenderer::addPart(const std::vector<Shape>& shapes) {
  ctx_->makeCurrent();
  unsigned l = glGenLists(1);
  if (!l) throw std::runtime_error("PrimitiveRenderer: glGenLists failed");
  glNewList(l, GL_COMPILE);
  for (const Shape& s : shapes) {
    glColor3f(s.color.r, s.color.g, s.color.b);
    glPushMatrix();
    loadPose(s.pose);
    switch (s.type) {
      case ShapeType::Box: drawBox(s.size); break;
      case ShapeType::Cylinder: drawCylinder(s.size.x(), s.size.y()); break;
      case ShapeType::Sphere: drawSphere(s.size.x()); break;
    }
    glPopMatrix();
  }
  glEndList();
  lists_.push_back(l);
  return static_cast<int>(lists_.size()) - 1;
}

int PrimitiveRenderer::addPart(const std::vector<Shape>& shapes, Color color) {
  std::vector<Shape> recoloured = shapes;
  for (Shape& s : recoloured) s.color = color;
  return addPart(recoloured);
}

void PrimitiveRenderer::setCamera(const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                                  const Eigen::Vector3d& up, double fov_deg) {
  const Eigen::Vector3d f = (target - eye).normalized();
  const Eigen::Vector3d s = f.cross(up).normalized();
  const Eigen::Vector3d u = s.cross(f);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  for (int i = 0; i < 16; ++i) view_[i] = m.data()[i];
  fov_deg_ = fov_deg;
}

core::Image PrimitiveRenderer::render(const std::vector<Item>& items) {
  ctx_->makeCurrent();
  glClearColor(clear_.r, clear_.g, clear_.b, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  const double near = 0.05, far = 20.0;
  const double top = near * std::tan(fov_deg_ * M_PI / 360.0);
  const double right = top * width() / height();
  glFrustum(-right, right, -top, top, near, far);
  glMatrixMode(GL_MODELVIEW);
  glLoadMatrixd(view_);
  // Light from above, behind the camera, slightly from the left (world direction).
  const float light_dir[] = {-0.3f, -0.5f, 1.0f, 0.0f};
  glLightfv(GL_LIGHT0, GL_POSITION, light_dir);
  for (const Item& it : items) {
    if (it.part < 0 || it.part >= static_cast<int>(lists_.size()))
      throw std::out_of_range("PrimitiveRenderer: unknown part " + std::to_string(it.part));
    glPushMatrix();
    loadPose(it.pose);
    glCallList(lists_[it.part]);
    glPopMatrix();
  }
  glFinish();
  core::Image img(width(), height());
  const std::uint8_t* src = ctx_->rgba();
  const size_t n = static_cast<size_t>(width()) * height();
  for (size_t i = 0; i < n; ++i) {
    img.data[3 * i] = src[4 * i];
    img.data[3 * i + 1] = src[4 * i + 1];
    img.data[3 * i + 2] = src[4 * i + 2];
  }
  return img;
}

}  // namespace drs::sim
