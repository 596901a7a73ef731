#include "dr_strategy/sim/renderer.hpp"

#include <GL/osmesa.h>

#include <cmath>
#include <string>

#include "dr_strategy/core/error.hpp"

#include "dr_strategy/sim/gl_context.hpp"

namespace drs::sim {

namespace {

void color(const Color& c, float shade) { glColor3f(c.r * shade, c.g * shade, c.b * shade); }

// Texture coordinates so that one checker texel covers `tile` world units.
void vertex(double x, double y, double z, bool textured, double tile) {
  if (textured) glTexCoord2d(x / (2 * tile), y / (2 * tile));
  glVertex3d(x, y, z);
}

void topFace(const SceneBox& b, bool textured, double tile) {
  color(b.color, 1.0f);
  vertex(b.min[0], b.min[1], b.max[2], textured, tile);
  vertex(b.max[0], b.min[1], b.max[2], textured, tile);
  vertex(b.max[0], b.max[1], b.max[2], textured, tile);
  vertex(b.min[0], b.max[1], b.max[2], textured, tile);
}

void sideFaces(const SceneBox& b) {
  const double x0 = b.min[0], y0 = b.min[1], z0 = b.min[2], x1 = b.max[0], y1 = b.max[1], z1 = b.max[2];
  color(b.color, 0.65f);  // -y and +y faces
  glVertex3d(x0, y0, z0); glVertex3d(x1, y0, z0); glVertex3d(x1, y0, z1); glVertex3d(x0, y0, z1);
  glVertex3d(x1, y1, z0); glVertex3d(x0, y1, z0); glVertex3d(x0, y1, z1); glVertex3d(x1, y1, z1);
  color(b.color, 0.8f);  // -x and +x faces
  glVertex3d(x0, y1, z0); glVertex3d(x0, y0, z0); glVertex3d(x0, y0, z1); glVertex3d(x0, y1, z1);
  glVertex3d(x1, y0, z0); glVertex3d(x1, y1, z0); glVertex3d(x1, y1, z1); glVertex3d(x1, y0, z1);
}

// Draws floors (textured if asked) then everything else.
void drawScene(const std::vector<SceneBox>& boxes, FloorStyle floor, unsigned texture, bool sides) {
  const bool textured = floor.tile > 0;
  if (textured) {
    glEnable(GL_TEXTURE_2D);
    glBindTexture(GL_TEXTURE_2D, texture);
  }
  glBegin(GL_QUADS);
  for (const auto& b : boxes)
    if (b.kind == BoxKind::Floor) topFace(b, textured, floor.tile);
  glEnd();
  if (textured) glDisable(GL_TEXTURE_2D);
  glBegin(GL_QUADS);
  for (const auto& b : boxes)
    if (b.kind != BoxKind::Floor) {
      topFace(b, false, 1.0);
      if (sides) sideFaces(b);
    }
  glEnd();
}

}  // namespace

Renderer::Renderer(int width, int height, const std::vector<SceneBox>& boxes, Color clear,
                   FloorStyle floor, int supersample)
    : width_(width), height_(height), supersample_(supersample) {
  if (supersample < 1 || supersample > 8)
    throw core::InvalidInput("supersample " + std::to_string(supersample) + " outside 1..8");
  ctx_ = std::make_unique<GlContext>(width * supersample, height * supersample);
  ctx_->makeCurrent();
  glViewport(0, 0, width * supersample, height * supersample);
  glClearColor(clear.r, clear.g, clear.b, 1.0f);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LEQUAL);
  glDisable(GL_LIGHTING);
  glDisable(GL_DITHER);
  glShadeModel(GL_FLAT);
  if (floor.tile > 0) {
    // 2x2 checker, modulated by the floor colour.
    const auto hi = static_cast<GLubyte>(255), lo = static_cast<GLubyte>(255 * (1.0 - floor.contrast));
    const GLubyte texels[] = {hi, hi, hi, lo, lo, lo, lo, lo, lo, hi, hi, hi};
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glGenTextures(1, &texture_);
    glBindTexture(GL_TEXTURE_2D, texture_);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
    glTexEnvi(GL_TEXTURE_ENV, GL_TEXTURE_ENV_MODE, GL_MODULATE);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB, 2, 2, 0, GL_RGB, GL_UNSIGNED_BYTE, texels);
  }
  top_list_ = glGenLists(2);
  persp_list_ = top_list_ + 1;
  glNewList(top_list_, GL_COMPILE);
  drawScene(boxes, floor, texture_, false);
  glEndList();
  glNewList(persp_list_, GL_COMPILE);
  drawScene(boxes, floor, texture_, true);
  glEndList();
}

Renderer::~Renderer() {
  ctx_->makeCurrent();
  glDeleteLists(top_list_, 2);
  if (texture_) glDeleteTextures(1, &texture_);
}

int Renderer::width() const { return width_; }
int Renderer::height() const { return height_; }

core::Image Renderer::topDown(double cx, double cy, double half_w, double half_h, const Marker* marker,
                        std::optional<double> up_yaw) {
  ctx_->makeCurrent();
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  glOrtho(-half_w, half_w, -half_h, half_h, -10.0, 10.0);
  glMatrixMode(GL_MODELVIEW);
  glLoadIdentity();
  // Turning by 90 deg - up_yaw maps the direction (cos up_yaw, sin up_yaw) to +y, up.
  if (up_yaw) glRotated(90.0 - *up_yaw * 180.0 / M_PI, 0.0, 0.0, 1.0);
  glTranslated(-cx, -cy, 0.0);
  glCallList(top_list_);
  if (marker && marker->length > 0) {
    // A dart: tip ahead, two rear corners and a notch, so that its direction reads at 32 px.
    const double c = std::cos(marker->yaw), s = std::sin(marker->yaw), l = marker->length;
    auto at = [&](double f, double side) {
      glVertex3d(marker->x + l * (f * c - side * s), marker->y + l * (f * s + side * c), 5.0);
    };
    color(marker->color, 1.0f);
    glBegin(GL_TRIANGLES);
    at(0.6, 0.0); at(-0.4, 0.35); at(-0.15, 0.0);
    at(0.6, 0.0); at(-0.15, 0.0); at(-0.4, -0.35);
    glEnd();
  }
  return readImage();
}

core::Image Renderer::firstPerson(double x, double y, double z, double yaw, double fov_deg) {
  ctx_->makeCurrent();
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glMatrixMode(GL_PROJECTION);
  glLoadIdentity();
  const double near = 0.05, far = 100.0;
  const double top = near * std::tan(fov_deg * M_PI / 360.0);
  const double right = top * width_ / height_;
  glFrustum(-right, right, -top, top, near, far);
  glMatrixMode(GL_MODELVIEW);
  // Eye axes: right s = (sin, -cos, 0), up u = (0, 0, 1), back = -forward = (-cos, -sin, 0).
  const double c = std::cos(yaw), s = std::sin(yaw);
  const double m[16] = {s, 0, -c, 0,  -c, 0, -s, 0,  0, 1, 0, 0,
                        -(s * x - c * y), -z, c * x + s * y, 1};
  glLoadMatrixd(m);
  glCallList(persp_list_);
  return readImage();
}

core::Image Renderer::readImage() {
  glFinish();
  core::Image img(width_, height_);
  const std::uint8_t* src = ctx_->rgba();
  std::uint8_t* dst = img.data.data();
  const int k = supersample_, src_w = width_ * k;
  const unsigned area = static_cast<unsigned>(k * k);
  for (int y = 0; y < height_; ++y)
    for (int x = 0; x < width_; ++x)
      for (int c = 0; c < 3; ++c) {
        unsigned sum = 0;
        for (int dy = 0; dy < k; ++dy) {
          const std::uint8_t* row = src + 4 * (static_cast<size_t>(y * k + dy) * src_w + x * k) + c;
          for (int dx = 0; dx < k; ++dx) sum += row[4 * dx];
        }
        dst[3 * (static_cast<size_t>(y) * width_ + x) + c] = static_cast<std::uint8_t>((sum + area / 2) / area);
      }
  return img;
}

}  // namespace drs::sim
