#include "physics/world.h"

#include <BulletCollision/CollisionShapes/btHeightfieldTerrainShape.h>

#include <algorithm>
#include <cmath>

namespace physics {

TileRayHit rayTestTile(const tracks::HeightTile& t, const btVector3& from, const btVector3& to, int max_cells) {
  TileRayHit out;
  const double h = t.spacing_m;
  const double u0 = (from.x() - t.origin_x_m) / h, v0 = (from.y() - t.origin_y_m) / h;
  const double u1 = (to.x() - t.origin_x_m) / h, v1 = (to.y() - t.origin_y_m) / h;
  // Cells under the segment's ground projection; a point on the far edge of the grid belongs
  // to the last cell.
  auto cell = [](double c, int cells) { return std::clamp(int(std::floor(c)), 0, cells - 1); };
  const double u_min = std::min(u0, u1), u_max = std::max(u0, u1), v_min = std::min(v0, v1), v_max = std::max(v0, v1);
  if (u_max < 0 || v_max < 0 || u_min > t.nx - 1 || v_min > t.ny - 1) return out;  // off the tile
  const int i_lo = cell(u_min, t.nx - 1), i_hi = cell(u_max, t.nx - 1);
  const int j_lo = cell(v_min, t.ny - 1), j_hi = cell(v_max, t.ny - 1);
  if ((i_hi - i_lo + 1) * (j_hi - j_lo + 1) > max_cells) {
    out.handled = false;
    return out;
  }
  const double du = u1 - u0, dv = v1 - v0, dz = to.z() - from.z();
  auto height = [&](int i, int j) { return double(t.height_m[size_t(j) * t.nx + i]); };
  for (int j = j_lo; j <= j_hi; ++j)
    for (int i = i_lo; i <= i_hi; ++i) {
      const double z00 = height(i, j), z10 = height(i + 1, j), z01 = height(i, j + 1), z11 = height(i + 1, j + 1);
      // Local cell coordinates a = u − i, b = v − j in [0, 1]. The diagonal from (i+1, j) to
      // (i, j+1), a + b = 1, splits the cell: below it the plane through z00, z10, z01, above it
      // the plane through z10, z11, z01 (Bullet's default triangulation, checked by a test).
      const double a0 = u0 - i, b0 = v0 - j;
      for (int half = 0; half < 2; ++half) {
        // Plane z = c + ga·a + gb·b.
        const double ga = half == 0 ? z10 - z00 : z11 - z01;
        const double gb = half == 0 ? z01 - z00 : z11 - z10;
        const double c = half == 0 ? z00 : z11 - ga - gb;
        // Gap between the segment and the plane, linear in the fraction f: g(f) = g0 + f·(g1 − g0).
        const double g0 = from.z() - (c + ga * a0 + gb * b0);
        const double g1 = g0 + dz - (ga * du + gb * dv);
        // Downward crossings only: a wheel's ray starts above the ground; one that starts
        // below it has no ground to stand on (Bullet would report the face from underneath).
        if (g0 < 0 || g1 > 0 || g0 == g1) continue;
        const double f = g0 / (g0 - g1);
        if (f >= out.fraction) continue;
        const double a = a0 + f * du, b = b0 + f * dv;
        constexpr double eps = 1e-12;
        if (a < -eps || a > 1 + eps || b < -eps || b > 1 + eps) continue;
        if (half == 0 ? a + b > 1 + eps : a + b < 1 - eps) continue;  // on the other triangle
        out.hit = true;
        out.fraction = f;
      }
    }
  if (out.hit) out.point = from + (to - from) * out.fraction;
  return out;
}

TileRayHit bulletRayTest(const btCollisionObject& object, const btVector3& from, const btVector3& to) {
  btCollisionWorld::ClosestRayResultCallback cb(from, to);
  btTransform ft, tt;
  ft.setIdentity();
  tt.setIdentity();
  ft.setOrigin(from);
  tt.setOrigin(to);
  btCollisionWorld::rayTestSingle(ft, tt, const_cast<btCollisionObject*>(&object), object.getCollisionShape(),
                                  object.getWorldTransform(), cb);
  TileRayHit hit;
  hit.hit = cb.hasHit();
  hit.fraction = cb.m_closestHitFraction;
  hit.point = cb.m_hitPointWorld;
  return hit;
}

void* TerrainRaycaster::castRay(const btVector3& from, const btVector3& to,
                                btVehicleRaycasterResult& result) {
  last_ = TerrainHit{};
  // Only the tile under the ray start is tested: no broadphase, never the car's own chassis.
  const tracks::HeightTile* tile = track_.tileContaining(from.x(), from.y(), tile_hint_);
  if (!tile) return nullptr;
  const tracks::HeightTile& t = *tile;
  const size_t k = size_t(tile - track_.tiles().data());
  // The wheel's ray is short and near vertical: a direct test of the few cells under it costs
  // a tenth of Bullet's generic ray test (which stays as the fallback for long rays).
  TileRayHit hit = rayTestTile(t, from, to);
  if (!hit.handled) hit = bulletRayTest(*tiles_[k], from, to);
  if (!hit.hit) return nullptr;
  const btVector3& p = hit.point;
  const auto n = track_.normalAt(p.x(), p.y(), tile_hint_);
  result.m_hitPointInWorld = p;
  result.m_hitNormalInWorld = btVector3(n[0], n[1], n[2]);
  result.m_distFraction = hit.fraction;
  last_.hit = true;
  last_.x_m = p.x();
  last_.y_m = p.y();
  last_.z_m = p.z();
  last_.normal[0] = n[0];
  last_.normal[1] = n[1];
  last_.normal[2] = n[2];
  last_.surface = track_.surfaceAt(p.x(), p.y());
  last_.mu = track_.surfaceInfo(last_.surface).mu;
  last_.tile = int(k);
  last_.cell_i = int(std::floor((p.x() - t.origin_x_m) / t.spacing_m));
  last_.cell_j = int(std::floor((p.y() - t.origin_y_m) / t.spacing_m));
  return tiles_[k];
}

World::World(const tracks::Track& track, const WorldSettings& settings)
    : track_(track), settings_(settings) {
  collision_config_ = std::make_unique<btDefaultCollisionConfiguration>();
  dispatcher_ = std::make_unique<btCollisionDispatcher>(collision_config_.get());
  broadphase_ = std::make_unique<btDbvtBroadphase>();
  solver_ = std::make_unique<btSequentialImpulseConstraintSolver>();
  dynamics_ = std::make_unique<btDiscreteDynamicsWorld>(dispatcher_.get(), broadphase_.get(),
                                                        solver_.get(), collision_config_.get());
  dynamics_->setGravity(btVector3(0, 0, -settings_.gravity_mps2));
  dynamics_->getSolverInfo().m_numIterations = settings_.solver_iterations;
  dynamics_->getSolverInfo().m_solverMode &= ~SOLVER_RANDMIZE_ORDER;
  // Resolve every penetration by split impulse: with Baumgarte correction a 1 kHz step turns a
  // few centimetres of penetration into metres per second and a touched cone would take off.
  dynamics_->getSolverInfo().m_splitImpulse = 1;
  dynamics_->getSolverInfo().m_splitImpulsePenetrationThreshold = 0;
  // Static terrain never moves: only moving bodies need their bounding boxes refreshed.
  dynamics_->setForceUpdateAllAabbs(false);

  // Terrain: one static object per tile. Bullet centres the shape between its min and max
  // height and on the grid's middle, and keeps a pointer to the heights (no copy).
  for (const tracks::HeightTile& t : track.tiles()) {
    const double lo = t.min_height_m, hi = std::max(t.max_height_m, float(t.min_height_m + 1e-3f));
    auto shape = std::make_unique<btHeightfieldTerrainShape>(t.nx, t.ny, t.height_m.data(), lo, hi,
                                                             2, false);
    shape->setLocalScaling(btVector3(t.spacing_m, t.spacing_m, 1.0));
    // A static (mass 0) rigid body rather than a bare collision object: Bullet's stock
    // btDefaultVehicleRaycaster only accepts rigid bodies as ground.
    auto obj = std::make_unique<btRigidBody>(btRigidBody::btRigidBodyConstructionInfo(0, nullptr, shape.get()));
    btTransform tr;
    tr.setIdentity();
    tr.setOrigin(btVector3(t.origin_x_m + 0.5 * (t.nx - 1) * t.spacing_m,
                           t.origin_y_m + 0.5 * (t.ny - 1) * t.spacing_m, 0.5 * (lo + hi)));
    obj->setWorldTransform(tr);
    obj->setFriction(1.0);
    obj->setCollisionFlags(obj->getCollisionFlags() | btCollisionObject::CF_STATIC_OBJECT);
    // Static terrain counts as asleep, so sleeping cones resting on it cost nothing per step
    // (Bullet skips pairs of two inactive objects; the chassis keeps its pairs alive).
    obj->setActivationState(ISLAND_SLEEPING);
    // Terrain answers everyone but terrain: our chassis and cones, and the stock raycaster's
    // default-filter rays. Neighbouring tiles overlap on their shared edge; without the
    // exclusion each such pair would be visited by the dispatcher every step.
    dynamics_->addRigidBody(obj.get(), kGroupTerrain, btBroadphaseProxy::AllFilter & ~kGroupTerrain);
    terrain_objects_.push_back(obj.get());
    terrain_shapes_.push_back(std::move(shape));
    terrain_owned_.push_back(std::move(obj));
  }
  raycaster_ = std::make_unique<TerrainRaycaster>(track_, terrain_objects_);

  // Cones: light bodies standing on the ground, asleep until something touches them.
  for (const tracks::Cone& c : track.cones()) {
    // The cone shape is centred half-way up; shift it so the body origin is the cone's base.
    auto cone = std::make_unique<btConeShapeZ>(c.base_radius_m, c.height_m);
    auto compound = std::make_unique<btCompoundShape>();
    btTransform local;
    local.setIdentity();
    local.setOrigin(btVector3(0, 0, 0.5 * c.height_m));
    compound->addChildShape(local, cone.get());
    btVector3 inertia(0, 0, 0);
    compound->calculateLocalInertia(settings_.cone_mass_kg, inertia);
    btTransform tr;
    tr.setIdentity();
    // Stand the cone on its collision margin, not sunk into the ground by it.
    const btVector3 base(c.x_m, c.y_m, track.heightAt(c.x_m, c.y_m) + cone->getMargin());
    tr.setOrigin(base);
    auto ms = std::make_unique<btDefaultMotionState>(tr);
    btRigidBody::btRigidBodyConstructionInfo ci(settings_.cone_mass_kg, ms.get(), compound.get(),
                                                inertia);
    ci.m_friction = 0.8;
    // A knocked-over cone on tarmac scrapes to a stop within a few metres; without rolling
    // resistance Bullet's cone rolls on indefinitely (and costs contact work every step).
    ci.m_rollingFriction = 0.05;
    ci.m_spinningFriction = 0.05;
    ci.m_linearDamping = 0.1;
    ci.m_angularDamping = 0.3;
    auto body = std::make_unique<btRigidBody>(ci);
    body->setActivationState(ISLAND_SLEEPING);
    dynamics_->addRigidBody(body.get(), kGroupCone, kGroupTerrain | kGroupChassis | kGroupCone);
    cone_start_.push_back(base);
    cone_shapes_.push_back(std::move(cone));
    cone_compounds_.push_back(std::move(compound));
    cone_motion_.push_back(std::move(ms));
    cones_.push_back(std::move(body));
    cone_down_.push_back(false);
  }
}

World::~World() {
  for (auto& c : cones_) dynamics_->removeRigidBody(c.get());
  for (auto& o : terrain_owned_) dynamics_->removeRigidBody(o.get());
}

void World::step() {
  dynamics_->stepSimulation(settings_.step_s, 1, settings_.step_s);
  ++tick_;
  // A knocked-over cone is run over and squashed by the car (a soft 1 kg PVC cone). As a rigid
  // 1 kg body under a 1420 kg car, Bullet's solver instead holds the car up on it (a mass ratio
  // of 1:1400): past the lane change's limit on snow the body rose 0.2-0.45 m on fallen cones,
  // lost 26 km/h in 0.1 s and rolled over. So a cone lying down stops meeting the chassis; it
  // still meets the ground and the other cones (and it still counts as hit).
  for (size_t i = 0; i < cones_.size(); ++i) {
    btRigidBody& c = *cones_[i];
    if (cone_down_[i] || !c.isActive()) continue;
    if (c.getWorldTransform().getBasis().getColumn(2).z() > kConeDownAxisZ) continue;
    cone_down_[i] = true;
    c.getBroadphaseHandle()->m_collisionFilterMask = kGroupTerrain | kGroupCone;
    dynamics_->refreshBroadphaseProxy(&c);  // the mask is read only when a pair is added
  }
}

std::vector<bool> World::conesHitMask() const {
  std::vector<bool> hit(cones_.size(), false);
  for (size_t i = 0; i < cones_.size(); ++i) {
    const btTransform& tr = cones_[i]->getWorldTransform();
    const btVector3 d = tr.getOrigin() - cone_start_[i];
    const double up = tr.getBasis().getColumn(2).z();  // cos of the tilt
    hit[i] = d.length() > 0.05 || up < std::cos(10 * 3.14159265358979323846 / 180);
  }
  return hit;
}

int World::conesHit() const {
  int n = 0;
  for (bool h : conesHitMask()) n += h;
  return n;
}

std::vector<std::array<double, 3>> World::conePositions() const {
  std::vector<std::array<double, 3>> p;
  for (const auto& c : cones_) {
    const btVector3& o = c->getWorldTransform().getOrigin();
    p.push_back({o.x(), o.y(), o.z()});
  }
  return p;
}

std::vector<ConePose> World::conePoses() const {
  std::vector<ConePose> poses;
  poses.reserve(cones_.size());
  for (size_t i = 0; i < cones_.size(); ++i) {
    const btTransform& tr = cones_[i]->getWorldTransform();
    // The body stands on its collision margin (see the constructor): the drawn base disc is
    // that margin below the origin along the cone's own axis, on the ground.
    const btVector3 base =
        tr.getOrigin() - tr.getBasis().getColumn(2) * cone_shapes_[i]->getMargin();
    btScalar yaw = 0, pitch = 0, roll = 0;
    tr.getBasis().getEulerZYX(yaw, pitch, roll);  // R = Rz(yaw) Ry(pitch) Rx(roll)
    poses.push_back({base.x(), base.y(), base.z(), roll, pitch, yaw});
  }
  return poses;
}

}  // namespace physics
