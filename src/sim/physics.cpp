#include "physics.hpp"

#include <mutex>

namespace drs::sim {

void ensureOdeInit() {
  static std::once_flag once;
  std::call_once(once, [] { dInitODE2(0); });
}

OdeWalls::OdeWalls(const std::vector<SceneBox>& walls, double probe_radius) {
  ensureOdeInit();
  space_ = dHashSpaceCreate(nullptr);
  for (const SceneBox& b : walls) {
    dGeomID g = dCreateBox(space_, b.max[0] - b.min[0], b.max[1] - b.min[1], b.max[2] - b.min[2]);
    dGeomSetPosition(g, (b.min[0] + b.max[0]) / 2, (b.min[1] + b.max[1]) / 2, (b.min[2] + b.max[2]) / 2);
  }
  probe_ = dCreateSphere(nullptr, probe_radius);
}

OdeWalls::~OdeWalls() {
  if (probe_) dGeomDestroy(probe_);
  if (space_) dSpaceDestroy(space_);  // destroys the contained geoms (cleanup mode on)
}

namespace {
struct OverlapQuery {
  bool hit = false;
};
void overlapCallback(void* data, dGeomID a, dGeomID b) {
  auto* q = static_cast<OverlapQuery*>(data);
  if (q->hit) return;
  dContactGeom c;
  if (dCollide(a, b, 1, &c, sizeof(dContactGeom)) > 0) q->hit = true;
}
}  // namespace

bool OdeWalls::overlaps(double x, double y, double z) const {
  dGeomSetPosition(probe_, x, y, z);
  OverlapQuery q;
  dSpaceCollide2(probe_, reinterpret_cast<dGeomID>(space_), &q, &overlapCallback);
  return q.hit;
}

OdeBall::OdeBall(const OdeWalls& walls, double radius) : walls_(walls), radius_(radius) {
  ensureOdeInit();
  world_ = dWorldCreate();
  dWorldSetGravity(world_, 0, 0, 0);
  dWorldSetERP(world_, 0.4);
  dWorldSetCFM(world_, 1e-6);
  contacts_ = dJointGroupCreate(0);
  body_ = dBodyCreate(world_);
  dMass m;
  dMassSetSphereTotal(&m, 1.0, radius);
  dBodySetMass(body_, &m);
  geom_ = dCreateSphere(nullptr, radius);
  dGeomSetBody(geom_, body_);
  place(0, 0);
}

OdeBall::~OdeBall() {
  if (geom_) dGeomDestroy(geom_);
  if (contacts_) dJointGroupDestroy(contacts_);
  if (world_) dWorldDestroy(world_);  // destroys the body
}

void OdeBall::place(double x, double y) {
  dBodySetPosition(body_, x, y, radius_);
  dBodySetLinearVel(body_, 0, 0, 0);
  dBodySetAngularVel(body_, 0, 0, 0);
  const dQuaternion identity = {1, 0, 0, 0};
  dBodySetQuaternion(body_, identity);
}

void OdeBall::nearCallback(void* data, dGeomID a, dGeomID b) {
  auto* self = static_cast<OdeBall*>(data);
  dContact contact[4];
  int n = dCollide(a, b, 4, &contact[0].geom, sizeof(dContact));
  for (int i = 0; i < n; ++i) {
    contact[i].surface.mode = dContactSoftERP | dContactSoftCFM;
    contact[i].surface.mu = 0.0;
    contact[i].surface.soft_erp = 0.5;
    contact[i].surface.soft_cfm = 1e-5;
    dJointID j = dJointCreateContact(self->world_, self->contacts_, &contact[i]);
    dJointAttach(j, dGeomGetBody(contact[i].geom.g1), dGeomGetBody(contact[i].geom.g2));
  }
}

void OdeBall::step(double vx, double vy, double dt) {
  const dReal* v = dBodyGetLinearVel(body_);
  const double tau = 0.1;  // velocity servo time constant
  dBodyAddForce(body_, (vx - v[0]) / tau, (vy - v[1]) / tau, 0);
  dSpaceCollide2(geom_, reinterpret_cast<dGeomID>(walls_.space()), this, &nearCallback);
  dWorldStep(world_, dt);
  dJointGroupEmpty(contacts_);
  // Keep it on the floor plane: the ball rolls in the plane only.
  const dReal* p = dBodyGetPosition(body_);
  const dReal* nv = dBodyGetLinearVel(body_);
  dBodySetPosition(body_, p[0], p[1], radius_);
  dBodySetLinearVel(body_, nv[0], nv[1], 0);
  dBodySetAngularVel(body_, 0, 0, 0);
}

void OdeBall::position(double& x, double& y) const {
  const dReal* p = dBodyGetPosition(body_);
  x = p[0];
  y = p[1];
}

void OdeBall::velocity(double& vx, double& vy) const {
  const dReal* v = dBodyGetLinearVel(body_);
  vx = v[0];
  vy = v[1];
}

}  // namespace drs::sim
