#include "sim/physics_world.h"

#include <LinearMath/btConvexHullComputer.h>
#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>

#include "core/input_error.h"
#include "sim/furniture.h"

namespace cogrec::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Fixed 240 Hz steps, one per stepSimulation call, so runs repeat bit for bit.
constexpr btScalar kStepS = btScalar(1.0 / 240.0);
constexpr int kMaxSettleSteps = 20 * 240;
// Our own sleep test, on poses rather than velocities (tall objects jitter in place at a few
// 0.1 rad/s): at rest once no object moved more than these over the last kRestSteps (0.2 s).
constexpr int kRestSteps = 48;
constexpr double kRestMoveM = 0.0005;
constexpr double kRestTurnRad = 0.005;

constexpr double kDropHeightM = 0.01;
// Hulls and boxes carry polyhedral features, so contacts between them are clipped on the faces
// themselves and the margin does not grow the surface; it only pads the robot-cylinder tests.
// Box margins lie inside their extents.
constexpr double kHullMarginM = 0.002;
constexpr double kStaticMarginM = 0.002;
constexpr int kMaxHullPoints = 100;
constexpr int kHullDirections = 256;
constexpr double kBaseFaceToleranceM = 0.0001;
constexpr double kLinearDamping = 0.05;
constexpr double kAngularDamping = 0.05;
// Bullet caps these torques at the coefficient times the normal force, so they act as levers
// [m]. Rolling: enough to stop a lying cylinder, too little to hold an object whose mass
// overhangs an edge. Spinning: about what Coulomb friction gives a can's flat base (2/3 mu r).
constexpr double kRollingFriction = 0.002;
constexpr double kSpinningFriction = 0.01;
// Against furniture the catalogue's friction is the coefficient (Bullet multiplies the two).
constexpr double kFurnitureFriction = 1.0;

constexpr int kSpawnTries = 100;
constexpr double kSpawnGapM = 0.002;
constexpr int kMaxReplacements = 10;
constexpr double kMaxPenetrationM = 0.005;
constexpr double kFellBelowM = 0.01;
constexpr double kRestHeightToleranceM = 0.005;
constexpr double kMaxStandingTiltRad = 20.0 * kPi / 180.0;


// The robot's cylinder is lifted off the floor so that the floor never touches it.
constexpr double kBaseLiftM = 0.01;
constexpr double kMaxPathStepM = 0.01;

// Uniform in [0, 1) with 53 random bits from raw mt19937 output: the same on every standard
// library, unlike std::uniform_real_distribution.
double Uniform01(std::mt19937& rng) {
  const std::uint64_t high = rng() >> 5;  // 27 bits
  const std::uint64_t low = rng() >> 6;   // 26 bits
  return static_cast<double>((high << 26) | low) * (1.0 / 9007199254740992.0);
}

std::string Format(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.3g", value);
  return text;
}

std::string FormatXy(double x, double y) {
  char text[64];
  std::snprintf(text, sizeof(text), "(%.2f, %.2f)", x, y);
  return text;
}

btVector3 ToBt(const Eigen::Vector3d& v) {
  return btVector3(btScalar(v.x()), btScalar(v.y()), btScalar(v.z()));
}

RigidTransform ToEigen(const btTransform& X) {
  RigidTransform out = RigidTransform::Identity();
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) out.linear()(i, j) = X.getBasis()[i][j];
    out.translation()(i) = X.getOrigin()[i];
  }
  return out;
}

btTransform PlanarTransform(double x, double y, double z, double yaw) {
  btTransform X;
  X.setIdentity();
  X.setOrigin(btVector3(btScalar(x), btScalar(y), btScalar(z)));
  X.setRotation(btQuaternion(btVector3(0, 0, 1), btScalar(yaw)));
  return X;
}


std::array<double, 2> InWorldFrame(const TableConfig& table, double x_T, double y_T) {
  const double c = std::cos(table.yaw_rad);
  const double s = std::sin(table.yaw_rad);
  return {table.center_m[0] + c * x_T - s * y_T, table.center_m[1] + s * x_T + c * y_T};
}

bool OnTableTop(const TableConfig& table, double x_W, double y_W) {
  const std::array<double, 2> p_T = InTableFrame(table, x_W, y_W);
  return std::abs(p_T[0]) <= table.size_m[0] / 2 && std::abs(p_T[1]) <= table.size_m[1] / 2;
}

// A model's collision hull, in the frame of its centre of mass.
struct Hull {
  std::vector<btVector3> points;                    // relative to com_O
  Eigen::Vector3d com_O = Eigen::Vector3d::Zero();  // centre of mass in the model frame
  double radius_m = 0.0;    // largest horizontal distance of the hull from the model's z axis
  double bottom_z_m = 0.0;  // lowest point in the model frame (0 for a well-made mesh)
  double top_z_m = 0.0;     // highest point in the model frame
};

std::vector<btVector3> HullVertices(const btConvexHullComputer& hull) {
  std::vector<btVector3> vertices;
  for (int i = 0; i < hull.vertices.size(); ++i) vertices.push_back(hull.vertices[i]);
  return vertices;
}

// Keeps the vertices that are extreme in one of kHullDirections spread over the sphere, and every
// vertex of the base, so that an object still stands flat on it.
std::vector<btVector3> ReduceHull(const std::vector<btVector3>& vertices) {
  std::vector<bool> kept(vertices.size(), false);
  btScalar bottom_z = vertices[0].z();
  for (const btVector3& v : vertices) bottom_z = std::min(bottom_z, v.z());
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    kept[i] = vertices[i].z() < bottom_z + btScalar(kBaseFaceToleranceM);
  }
  const double golden_angle = kPi * (3.0 - std::sqrt(5.0));
  for (int k = 0; k < kHullDirections; ++k) {
    const double z = 1.0 - (2.0 * k + 1.0) / kHullDirections;
    const double r = std::sqrt(1.0 - z * z);
    const btVector3 direction(btScalar(r * std::cos(golden_angle * k)),
                              btScalar(r * std::sin(golden_angle * k)), btScalar(z));
    std::size_t best = 0;
    for (std::size_t i = 1; i < vertices.size(); ++i) {
      if (vertices[i].dot(direction) > vertices[best].dot(direction)) best = i;
    }
    kept[best] = true;
  }
  std::vector<btVector3> reduced;
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    if (kept[i]) reduced.push_back(vertices[i]);
  }
  return reduced;
}

// Volume and centroid of a convex hull from its faces, in double.
void HullVolumeCentroid(const btConvexHullComputer& hull, double* volume,
                        Eigen::Vector3d* centroid) {
  auto at = [&](int i) {
    const btVector3& v = hull.vertices[i];
    return Eigen::Vector3d(v.x(), v.y(), v.z());
  };
  Eigen::Vector3d reference = Eigen::Vector3d::Zero();
  for (int i = 0; i < hull.vertices.size(); ++i) reference += at(i);
  reference /= hull.vertices.size();
  double total = 0.0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (int f = 0; f < hull.faces.size(); ++f) {
    // Faces are counter-clockwise polygons seen from outside: fan them into tetrahedra.
    const btConvexHullComputer::Edge* first = &hull.edges[hull.faces[f]];
    const int a = first->getSourceVertex();
    int b = first->getTargetVertex();
    for (const btConvexHullComputer::Edge* e = first->getNextEdgeOfFace();
         e->getTargetVertex() != a; e = e->getNextEdgeOfFace()) {
      const int c = e->getTargetVertex();
      const double v = (at(a) - reference).dot((at(b) - reference).cross(at(c) - reference)) / 6.0;
      total += v;
      moment += v * (at(a) + at(b) + at(c) + reference) / 4.0;
      b = c;
    }
  }
  *volume = std::abs(total);
  *centroid = std::abs(total) > 0.0 ? Eigen::Vector3d(moment / total) : reference;
}

// `where` names the mesh in errors.
Hull MakeHull(const Mesh& mesh, const std::string& where) {
  auto fail = [&](const std::string& rule) { throw InputError(where + ": " + rule); };
  if (mesh.positions.size() < 4) fail("its mesh has fewer than 4 vertices");
  std::vector<btVector3> input;
  input.reserve(mesh.positions.size());
  for (const Eigen::Vector3f& p : mesh.positions) input.emplace_back(p.x(), p.y(), p.z());

  btConvexHullComputer exact;
  exact.compute(&input[0].x(), sizeof(btVector3), static_cast<int>(input.size()), 0, 0);
  std::vector<btVector3> vertices = HullVertices(exact);
  if (vertices.size() > static_cast<std::size_t>(kMaxHullPoints)) vertices = ReduceHull(vertices);

  btConvexHullComputer reduced;
  reduced.compute(&vertices[0].x(), sizeof(btVector3), static_cast<int>(vertices.size()), 0, 0);
  double volume = 0.0;
  Hull hull;
  if (reduced.vertices.size() >= 4) HullVolumeCentroid(reduced, &volume, &hull.com_O);
  if (!(volume > 1e-9)) fail("its mesh encloses no volume (a flat or degenerate convex hull)");

  for (const btVector3& v : HullVertices(reduced)) {
    hull.radius_m = std::max(hull.radius_m, std::hypot(double(v.x()), double(v.y())));
  }
  hull.bottom_z_m = hull.top_z_m = vertices[0].z();
  for (const btVector3& v : vertices) {
    hull.bottom_z_m = std::min(hull.bottom_z_m, double(v.z()));
    hull.top_z_m = std::max(hull.top_z_m, double(v.z()));
  }

  const btVector3 com = ToBt(hull.com_O);
  for (const btVector3& v : HullVertices(reduced)) hull.points.push_back(v - com);
  return hull;
}

// Whether an object at X_WO stands: its z axis within kMaxStandingTiltRad of the vertical.
bool Upright(const RigidTransform& X_WO) {
  return X_WO.linear()(2, 2) >= std::cos(kMaxStandingTiltRad);
}

// Keeps the deepest contact between two collision objects.
struct ClosestContact final : btCollisionWorld::ContactResultCallback {
  btScalar distance = BT_LARGE_FLOAT;
  btScalar addSingleResult(btManifoldPoint& point, const btCollisionObjectWrapper*, int, int,
                           const btCollisionObjectWrapper*, int, int) override {
    distance = std::min(distance, point.getDistance());
    return 0;
  }
};

// Collects what the robot's cylinder penetrates, skipping the floor.
struct BaseContacts final : btCollisionWorld::ContactResultCallback {
  const btCollisionObject* probe = nullptr;
  const btCollisionObject* floor = nullptr;
  int first_hit = -1;  // smallest user index hit, so the named obstacle does not depend on order

  bool needsCollision(btBroadphaseProxy* proxy) const override {
    return proxy->m_clientObject != floor && ContactResultCallback::needsCollision(proxy);
  }
  btScalar addSingleResult(btManifoldPoint& point, const btCollisionObjectWrapper* a, int, int,
                           const btCollisionObjectWrapper* b, int, int) override {
    if (point.getDistance() >= 0) return 0;
    const btCollisionObject* other =
        a->getCollisionObject() == probe ? b->getCollisionObject() : a->getCollisionObject();
    if (other == floor) return 0;
    const int index = other->getUserIndex();
    if (first_hit < 0 || index < first_hit) first_hit = index;
    return 0;
  }
};

}  // namespace

struct PhysicsWorld::Impl {
  struct Object {
    const ObjectConfig* config = nullptr;
    const TableConfig* table = nullptr;
    const Hull* hull = nullptr;
    std::unique_ptr<btRigidBody> body;
    int replacements = 0;
    int support = -1;  // the object it is stacked on, or -1 when it stands on its table
  };

  Impl(const WorldConfig& world, double robot_radius_m, double robot_height_m);
  ~Impl();

  // "worlds/room.yaml: objects[2] 'red_can'", to begin error messages about object i.
  std::string Describe(std::size_t i) const {
    return (world.file.empty() ? std::string("world") : world.file) + ": objects[" +
           std::to_string(i) + "] '" + world.objects[i].name + "'";
  }
  // Describe(i) with how a fixed or stacked object i was placed: "... (fixed placement)",
  // "... (on 'box')".
  std::string DescribeGivenSpot(std::size_t i) const {
    const ObjectPlacement& placement = world.objects[i].placement;
    return Describe(i) + (placement.Stacked() ? " (on '" + placement.on_object + "')"
                                              : std::string(" (fixed placement)"));
  }
  // `shape` is owned by `shapes`.
  btRigidBody* AddStatic(btCollisionShape* shape, const btTransform& X_WS, const std::string& name);
  btBoxShape* Box(double sx, double sy, double sz);
  // The floor, walls and tables of FurnitureBoxes(), each a static box.
  void AddFurniture();
  void AddObjects(const Catalogue& catalogue, const std::map<std::string, Mesh>& meshes);
  btTransform SpawnTransform(const Object& object, double x, double y, double yaw) const;
  // A stacked object's spawn pose: its offset and yaw on its support's present pose, dropped
  // onto the support's top.
  btTransform StackedSpawnTransform(const Object& object) const;
  // Why a stacked object is not standing on its support after settling, or "".
  std::string OffSupport(const Object& object) const;
  // The first of `placed` that object i comes closer to than `gap_m`, or -1.
  int Blocking(std::size_t i, const std::vector<std::size_t>& placed, double gap_m);
  // Draws (or takes the fixed) spawn pose of object i, clear of `placed`.
  void Spawn(std::size_t i, const std::vector<std::size_t>& placed);
  // Spawns object i again, clear of all the others.
  void Respawn(std::size_t i);
  int Settle();
  // Returns the objects to re-place, each with why; throws for fixed objects.
  std::vector<std::pair<std::size_t, std::string>> FindMisplaced(double* max_penetration_m);
  RigidTransform X_WO(const Object& object) const;
  // What the robot's cylinder at `pose` touches ("the wall at x = 0 m", "table 'table'"...), or
  // an empty string when it is free.
  std::string BaseHit(const BasePose2d& pose);

  const WorldConfig world;
  std::mt19937 rng;
  btDefaultCollisionConfiguration collision_config;
  btCollisionDispatcher dispatcher{&collision_config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld dynamics{&dispatcher, &broadphase, &solver, &collision_config};

  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btRigidBody>> statics;
  std::map<std::string, Hull> hulls;
  std::vector<std::unique_ptr<btConvexHullShape>> hull_shapes;
  std::vector<Object> objects;
  std::vector<std::string> names;  // what each collision object is, by its user index
  const btCollisionObject* floor = nullptr;
  // Walls by side: x = 0, x = width, y = 0, y = length.
  std::array<std::string, 4> wall_names;

  double robot_radius_m;
  btCylinderShapeZ base_shape;
  btCollisionObject base_probe;
};

PhysicsWorld::Impl::Impl(const WorldConfig& world_config, double robot_radius_m,
                         double robot_height_m)
    : world(world_config),
      rng(world_config.seed),
      robot_radius_m(robot_radius_m),
      base_shape(btVector3(btScalar(robot_radius_m), btScalar(robot_radius_m),
                           btScalar((robot_height_m - kBaseLiftM) / 2))) {
  COGREC_CHECK(robot_radius_m > 0 && robot_height_m > 2 * kBaseLiftM,
               "PhysicsWorld needs a positive robot radius and a height above " +
                   Format(2 * kBaseLiftM) + " m");
  dynamics.setGravity(btVector3(0, 0, btScalar(-9.81)));
  // Boxes standing side by side settle without jitter with twice the default iterations.
  dynamics.getSolverInfo().m_numIterations = 20;
  base_shape.setMargin(btScalar(kStaticMarginM));
  base_probe.setCollisionShape(&base_shape);
}

PhysicsWorld::Impl::~Impl() {
  for (Object& object : objects) {
    if (object.body && object.body->isInWorld()) dynamics.removeRigidBody(object.body.get());
  }
  for (auto& body : statics) dynamics.removeRigidBody(body.get());
}

btBoxShape* PhysicsWorld::Impl::Box(double sx, double sy, double sz) {
  auto box =
      std::make_unique<btBoxShape>(btVector3(btScalar(sx / 2), btScalar(sy / 2), btScalar(sz / 2)));
  box->setMargin(btScalar(kStaticMarginM));
  box->initializePolyhedralFeatures();
  btBoxShape* raw = box.get();
  shapes.push_back(std::move(box));
  return raw;
}

btRigidBody* PhysicsWorld::Impl::AddStatic(btCollisionShape* shape, const btTransform& X_WS,
                                           const std::string& name) {
  auto body = std::make_unique<btRigidBody>(0.0, nullptr, shape);
  body->setWorldTransform(X_WS);
  body->setFriction(btScalar(kFurnitureFriction));
  body->setUserIndex(static_cast<int>(names.size()));
  body->setUserIndex2(-1);
  names.push_back(name);
  dynamics.addRigidBody(body.get());
  statics.push_back(std::move(body));
  return statics.back().get();
}

void PhysicsWorld::Impl::AddFurniture() {
  const std::vector<FurnitureBox> boxes = FurnitureBoxes(world);
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    const FurnitureBox& box = boxes[k];
    btTransform X_WB;
    X_WB.setOrigin(ToBt(box.X_WB.translation()));
    const Eigen::Quaterniond q(box.X_WB.linear());
    X_WB.setRotation(btQuaternion(btScalar(q.x()), btScalar(q.y()), btScalar(q.z()),
                                  btScalar(q.w())));
    const btCollisionObject* body =
        AddStatic(Box(box.size_m.x(), box.size_m.y(), box.size_m.z()), X_WB, box.name);
    // FurnitureBoxes lists the floor, then the walls at x = 0, x = width, y = 0, y = length.
    if (k == 0) floor = body;
    if (k >= 1 && k <= 4) wall_names[k - 1] = box.name;
  }
}

void PhysicsWorld::Impl::AddObjects(const Catalogue& catalogue,
                                    const std::map<std::string, Mesh>& meshes) {
  for (std::size_t i = 0; i < world.objects.size(); ++i) {
    const ObjectConfig& config = world.objects[i];
    const std::string where = Describe(i);
    const CatalogueEntry& entry = catalogue.Get(config.model, where);
    Object object;
    object.config = &config;
    for (const TableConfig& table : world.tables) {
      if (table.name == config.placement.table) object.table = &table;
    }
    if (!object.table) {
      throw InputError(where + ": unknown table '" + config.placement.table + "'");
    }
    const ObjectPlacement& placement = config.placement;
    if (placement.Stacked()) {
      for (std::size_t j = 0; j < i; ++j) {
        if (world.objects[j].name == placement.on_object) object.support = static_cast<int>(j);
      }
      if (object.support < 0) {
        throw InputError(where + ": on: no object '" + placement.on_object +
                         "' before it to stand on");
      }
    } else if (placement.fixed_xy_m) {
      const auto& xy = *placement.fixed_xy_m;
      if (!OnTableTop(*object.table, xy[0], xy[1])) {
        throw InputError(where + ": fixed position " + FormatXy(xy[0], xy[1]) +
                         " is not on table '" + object.table->name + "'");
      }
    } else {
      for (int axis = 0; axis < 2; ++axis) {
        const double half_region = placement.region_size_m[axis] / 2;
        if (placement.region_size_m[axis] < 0 ||
            std::abs(placement.region_center_m[axis]) + half_region >
                object.table->size_m[axis] / 2 + 1e-9) {
          throw InputError(where + ": placement region extends beyond table '" +
                           object.table->name + "' (" + Format(object.table->size_m[0]) + " x " +
                           Format(object.table->size_m[1]) + " m)");
        }
      }
    }

    auto hull_it = hulls.find(config.model);
    if (hull_it == hulls.end()) {
      const auto mesh_it = meshes.find(config.model);
      COGREC_CHECK(mesh_it != meshes.end(), "no mesh given for model '" + config.model + "'");
      hull_it = hulls
                    .emplace(config.model, MakeHull(mesh_it->second, entry.mesh_path + ": model '" +
                                                                         config.model + "'"))
                    .first;
    }
    object.hull = &hull_it->second;

    auto shape = std::make_unique<btConvexHullShape>(&object.hull->points[0].x(),
                                                     static_cast<int>(object.hull->points.size()),
                                                     static_cast<int>(sizeof(btVector3)));
    shape->setMargin(btScalar(kHullMarginM));
    shape->recalcLocalAabb();
    shape->initializePolyhedralFeatures();
    btVector3 inertia(0, 0, 0);
    shape->calculateLocalInertia(btScalar(entry.mass_kg), inertia);
    btRigidBody::btRigidBodyConstructionInfo info(btScalar(entry.mass_kg), nullptr, shape.get(),
                                                  inertia);
    info.m_friction = btScalar(entry.friction);
    info.m_rollingFriction = btScalar(kRollingFriction);
    info.m_spinningFriction = btScalar(kSpinningFriction);
    info.m_restitution = 0;
    info.m_linearDamping = btScalar(kLinearDamping);
    info.m_angularDamping = btScalar(kAngularDamping);
    object.body = std::make_unique<btRigidBody>(info);
    object.body->setActivationState(DISABLE_DEACTIVATION);
    object.body->setUserIndex(static_cast<int>(names.size()));
    object.body->setUserIndex2(static_cast<int>(i));
    names.push_back("object '" + config.name + "'");
    hull_shapes.push_back(std::move(shape));
    objects.push_back(std::move(object));
  }

  // Fixed objects first so that random ones keep clear of them, then the stacked ones on their
  // supports; each group in world-file order.
  enum class Kind { kFixed, kRegion, kStacked };
  auto kind = [](const Object& object) {
    const ObjectPlacement& placement = object.config->placement;
    return placement.Stacked() ? Kind::kStacked
                               : placement.fixed_xy_m ? Kind::kFixed : Kind::kRegion;
  };
  std::vector<std::size_t> placed;
  for (const Kind group : {Kind::kFixed, Kind::kRegion, Kind::kStacked}) {
    for (std::size_t i = 0; i < objects.size(); ++i) {
      if (kind(objects[i]) != group) continue;
      Spawn(i, placed);
      placed.push_back(i);
    }
  }
  for (Object& object : objects) dynamics.addRigidBody(object.body.get());
}

btTransform PhysicsWorld::Impl::SpawnTransform(const Object& object, double x, double y,
                                               double yaw) const {
  const double z = object.table->size_m[2] + kDropHeightM - object.hull->bottom_z_m;
  btTransform X_WCom = PlanarTransform(x, y, z, yaw);
  X_WCom.setOrigin(X_WCom * ToBt(object.hull->com_O));
  return X_WCom;
}

btTransform PhysicsWorld::Impl::StackedSpawnTransform(const Object& object) const {
  const Object& support = objects[object.support];
  const RigidTransform X_WS = X_WO(support);
  const ObjectPlacement& placement = object.config->placement;
  const Eigen::Vector3d p_W =
      X_WS * Eigen::Vector3d(placement.on_offset_m[0], placement.on_offset_m[1], 0.0);
  const Eigen::Vector3d x_axis = X_WS.linear().col(0);
  const double yaw = std::atan2(x_axis.y(), x_axis.x()) + placement.on_yaw_rad;
  const double z = X_WS.translation().z() + support.hull->top_z_m + kDropHeightM -
                   object.hull->bottom_z_m;
  btTransform X_WCom = PlanarTransform(p_W.x(), p_W.y(), z, yaw);
  X_WCom.setOrigin(X_WCom * ToBt(object.hull->com_O));
  return X_WCom;
}

std::string PhysicsWorld::Impl::OffSupport(const Object& object) const {
  const Object& support = objects[object.support];
  const RigidTransform X_WO_i = X_WO(object);
  const double base_z = X_WO_i.translation().z() + object.hull->bottom_z_m;
  const double top_z = X_WO(support).translation().z() + support.hull->top_z_m;
  if (!Upright(X_WO_i) || std::abs(base_z - top_z) > kRestHeightToleranceM) {
    return "does not stay on object '" + support.config->name + "' (slid off or toppled)";
  }
  return "";
}

int PhysicsWorld::Impl::Blocking(std::size_t i, const std::vector<std::size_t>& placed,
                                 double gap_m) {
  const Object& object = objects[i];
  const Eigen::Vector2d p_i = X_WO(object).translation().head<2>();
  for (const std::size_t j : placed) {
    const Object& other = objects[j];
    const double distance = (p_i - X_WO(other).translation().head<2>()).norm();
    if (distance >= object.hull->radius_m + other.hull->radius_m + gap_m) continue;
    // Bounding circles overlap: ask the hulls themselves.
    ClosestContact contact;
    contact.m_closestDistanceThreshold = btScalar(gap_m);
    dynamics.contactPairTest(object.body.get(), other.body.get(), contact);
    if (contact.distance < btScalar(gap_m)) return static_cast<int>(j);
  }
  return -1;
}

void PhysicsWorld::Impl::Spawn(std::size_t i, const std::vector<std::size_t>& placed) {
  Object& object = objects[i];
  const ObjectPlacement& placement = object.config->placement;
  auto put = [&](const btTransform& X_WCom) {
    object.body->setWorldTransform(X_WCom);
    object.body->setInterpolationWorldTransform(X_WCom);
    object.body->setLinearVelocity(btVector3(0, 0, 0));
    object.body->setAngularVelocity(btVector3(0, 0, 0));
    object.body->clearForces();
  };
  if (placement.Stacked() || placement.fixed_xy_m) {
    put(placement.Stacked() ? StackedSpawnTransform(object)
                            : SpawnTransform(object, (*placement.fixed_xy_m)[0],
                                             (*placement.fixed_xy_m)[1], placement.fixed_yaw_rad));
    if (const int other = Blocking(i, placed, 0.0); other >= 0) {
      throw InputError(DescribeGivenSpot(i) + " overlaps object '" + objects[other].config->name +
                       "' at its spot; move one of them");
    }
    return;
  }
  for (int attempt = 0; attempt < kSpawnTries; ++attempt) {
    const double u = Uniform01(rng);
    const double v = Uniform01(rng);
    const double yaw = 2 * kPi * Uniform01(rng);
    const std::array<double, 2> p_W = InWorldFrame(
        *object.table, placement.region_center_m[0] + (u - 0.5) * placement.region_size_m[0],
        placement.region_center_m[1] + (v - 0.5) * placement.region_size_m[1]);
    put(SpawnTransform(object, p_W[0], p_W[1], yaw));
    if (Blocking(i, placed, kSpawnGapM) < 0) return;
  }
  throw InputError(Describe(i) + ": no free spot in its region on table '" + object.table->name +
                   "' after " + std::to_string(kSpawnTries) +
                   " tries; enlarge the region or move its neighbours");
}

void PhysicsWorld::Impl::Respawn(std::size_t i) {
  std::vector<std::size_t> others;
  for (std::size_t j = 0; j < objects.size(); ++j) {
    if (j != i) others.push_back(j);
  }
  dynamics.getBroadphase()->getOverlappingPairCache()->cleanProxyFromPairs(
      objects[i].body->getBroadphaseHandle(), &dispatcher);
  Spawn(i, others);
}

int PhysicsWorld::Impl::Settle() {
  std::vector<btTransform> window_start;
  for (const Object& object : objects) window_start.push_back(object.body->getWorldTransform());
  int steps = 0;
  while (steps < kMaxSettleSteps) {
    dynamics.stepSimulation(kStepS, 0, kStepS);
    ++steps;
    if (steps % kRestSteps != 0) continue;
    bool at_rest = true;
    for (std::size_t i = 0; i < objects.size(); ++i) {
      const btTransform& X_WCom = objects[i].body->getWorldTransform();
      // One that fell below its table will be re-placed: no need to wait until it stops rolling.
      const bool fallen = X_WCom.getOrigin().z() < objects[i].table->size_m[2] - kFellBelowM;
      const bool still =
          X_WCom.getOrigin().distance(window_start[i].getOrigin()) < kRestMoveM &&
          X_WCom.getRotation().angleShortestPath(window_start[i].getRotation()) < kRestTurnRad;
      at_rest = at_rest && (fallen || still);
      window_start[i] = X_WCom;
    }
    if (at_rest) break;
  }
  return steps;
}

RigidTransform PhysicsWorld::Impl::X_WO(const Object& object) const {
  const RigidTransform X_WCom = ToEigen(object.body->getWorldTransform());
  RigidTransform X_WO = X_WCom;
  X_WO.translation() = X_WCom * Eigen::Vector3d(-object.hull->com_O);
  return X_WO;
}

std::vector<std::pair<std::size_t, std::string>> PhysicsWorld::Impl::FindMisplaced(
    double* max_penetration_m) {
  std::vector<std::string> why(objects.size());
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const Object& object = objects[i];
    const RigidTransform X_WO_i = X_WO(object);
    const Eigen::Vector3d p = X_WO_i.translation();
    const double base_z = p.z() + object.hull->bottom_z_m;
    const double top_z = object.table->size_m[2];
    if (object.support >= 0) {
      why[i] = OffSupport(object);
    } else if (base_z < top_z - kFellBelowM || !OnTableTop(*object.table, p.x(), p.y())) {
      why[i] = "fell off table '" + object.table->name + "'";
    } else if (!Upright(X_WO_i) || base_z > top_z + kRestHeightToleranceM) {
      why[i] =
          "does not stand on table '" + object.table->name + "' (toppled or on another object)";
    }
  }

  // Contacts at the settled poses, not those of the last step's start.
  dynamics.performDiscreteCollisionDetection();
  *max_penetration_m = 0.0;
  const int manifolds = dispatcher.getNumManifolds();
  for (int m = 0; m < manifolds; ++m) {
    const btPersistentManifold* manifold = dispatcher.getManifoldByIndexInternal(m);
    const int a = manifold->getBody0()->getUserIndex2();
    const int b = manifold->getBody1()->getUserIndex2();
    if (a < 0 || b < 0) continue;
    double penetration = 0.0;
    for (int c = 0; c < manifold->getNumContacts(); ++c) {
      penetration = std::max(penetration, -double(manifold->getContactPoint(c).getDistance()));
    }
    *max_penetration_m = std::max(*max_penetration_m, penetration);
    if (penetration <= kMaxPenetrationM) continue;
    // Re-place the one with a region, the later one when both have.
    const std::size_t first = std::min(a, b);
    const std::size_t second = std::max(a, b);
    const bool second_fixed = objects[second].config->placement.fixed_xy_m.has_value();
    const bool first_fixed = objects[first].config->placement.fixed_xy_m.has_value();
    const std::size_t victim = second_fixed && !first_fixed ? first : second;
    const std::size_t other = victim == first ? second : first;
    if (why[victim].empty()) {
      why[victim] = "interpenetrates object '" + objects[other].config->name + "' by " +
                    Format(penetration * 1000) + " mm";
    }
  }

  std::vector<std::pair<std::size_t, std::string>> misplaced;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    if (why[i].empty()) continue;
    const Object& object = objects[i];
    if (object.config->placement.Stacked()) {
      throw InputError(DescribeGivenSpot(i) + " " + why[i] +
                       " after settling; move it or stack it on a flat top");
    }
    if (object.config->placement.fixed_xy_m) {
      throw InputError(DescribeGivenSpot(i) + " " + why[i] + " after settling; move it");
    }
    misplaced.emplace_back(i, why[i]);
  }
  return misplaced;
}

std::string PhysicsWorld::Impl::BaseHit(const BasePose2d& pose) {
  // The room's rectangle first, so that a goal beyond a thin wall still names it.
  const double r = robot_radius_m;
  if (pose.x_m - r < 0) return wall_names[0];
  if (pose.x_m + r > world.room.width_m) return wall_names[1];
  if (pose.y_m - r < 0) return wall_names[2];
  if (pose.y_m + r > world.room.length_m) return wall_names[3];

  const double half_height = base_shape.getHalfExtentsWithMargin().z();
  base_probe.setWorldTransform(
      PlanarTransform(pose.x_m, pose.y_m, kBaseLiftM + half_height, pose.yaw_rad));
  BaseContacts contacts;
  contacts.probe = &base_probe;
  contacts.floor = floor;
  dynamics.contactTest(&base_probe, contacts);
  return contacts.first_hit < 0 ? std::string() : names[contacts.first_hit];
}

PhysicsWorld::PhysicsWorld(const WorldConfig& world, const Catalogue& catalogue,
                           const std::map<std::string, Mesh>& meshes, double robot_radius_m,
                           double robot_height_m)
    : impl_(std::make_unique<Impl>(world, robot_radius_m, robot_height_m)) {
  // Order matters for bit-identical runs: room, tables, then objects in world-file order.
  impl_->AddFurniture();
  impl_->AddObjects(catalogue, meshes);

  while (true) {
    report_.steps += impl_->Settle();
    const auto misplaced = impl_->FindMisplaced(&report_.max_penetration_m);
    if (misplaced.empty()) break;
    std::vector<bool> moved(impl_->objects.size(), false);
    for (const auto& [i, why] : misplaced) {
      Impl::Object& object = impl_->objects[i];
      if (++object.replacements > kMaxReplacements) {
        throw InputError(impl_->Describe(i) + " still " + why + " after " +
                         std::to_string(kMaxReplacements) +
                         " re-placements; enlarge its region or clear it");
      }
      impl_->Respawn(i);
      moved[i] = true;
      ++report_.replacements;
    }
    // What stood on a re-placed object goes with it (supports come first in the world).
    for (std::size_t i = 0; i < impl_->objects.size(); ++i) {
      const int support = impl_->objects[i].support;
      if (support < 0 || !moved[support]) continue;
      impl_->Respawn(i);
      moved[i] = true;
    }
  }

  for (std::size_t i = 0; i < impl_->objects.size(); ++i) {
    const Impl::Object& object = impl_->objects[i];
    SettledObject settled;
    settled.name = object.config->name;
    settled.model = object.config->model;
    settled.label_id = static_cast<int>(i) + 1;
    settled.X_WO = impl_->X_WO(object);
    objects_.push_back(settled);
  }
}

PhysicsWorld::~PhysicsWorld() = default;

bool PhysicsWorld::BaseCollides(const BasePose2d& pose) const {
  return !impl_->BaseHit(pose).empty();
}

BaseMotion PhysicsWorld::MoveBase(const BasePose2d& from, const BasePose2d& goal) const {
  auto hit = [&](const BasePose2d& pose) { return impl_->BaseHit(pose); };
  BaseMotion result;
  result.final_pose = from;
  if (const std::string what = hit(from); !what.empty()) {
    result.message =
        "base at the start " + FormatXy(from.x_m, from.y_m) + " already touches " + what;
    return result;
  }
  const double dx = goal.x_m - from.x_m;
  const double dy = goal.y_m - from.y_m;
  const int samples = std::max(1, static_cast<int>(std::ceil(std::hypot(dx, dy) / kMaxPathStepM)));
  for (int k = 1; k <= samples; ++k) {
    const double t = static_cast<double>(k) / samples;
    const BasePose2d pose{from.x_m + t * dx, from.y_m + t * dy, from.yaw_rad};
    if (const std::string what = hit(pose); !what.empty()) {
        result.message = "base would hit " + what + " at " + FormatXy(pose.x_m, pose.y_m);
      return result;
    }
    result.final_pose = pose;
  }
  // Turning in place cannot collide: the base is a cylinder about its own axis.
  result.reached = true;
  result.final_pose = goal;
  return result;
}

}  // namespace cogrec::sim
