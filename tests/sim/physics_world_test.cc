#include "sim/physics_world.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/input_error.h"
#include "sim/robot_model.h"

namespace cogrec::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRobotRadiusM = 0.25;
constexpr double kRobotHeightM = 1.22;
constexpr double kTableYawRad = 0.3;

// An upright cylinder in the model frame: base at z = 0, centred on the z axis.
Mesh CylinderMesh(float radius, float height, int segments = 32) {
  Mesh mesh;
  for (const float z : {0.0f, height}) {
    mesh.positions.emplace_back(0.0f, 0.0f, z);
    for (int k = 0; k < segments; ++k) {
      const float a = 2.0f * static_cast<float>(kPi) * k / segments;
      mesh.positions.emplace_back(radius * std::cos(a), radius * std::sin(a), z);
    }
  }
  const auto ring = [&](int level, int k) {
    return static_cast<std::uint32_t>(level * (segments + 1) + 1 + k % segments);
  };
  for (int k = 0; k < segments; ++k) {
    mesh.indices.insert(mesh.indices.end(), {0u, ring(0, k + 1), ring(0, k)});
    mesh.indices.insert(mesh.indices.end(),
                        {static_cast<std::uint32_t>(segments + 1), ring(1, k), ring(1, k + 1)});
    mesh.indices.insert(mesh.indices.end(), {ring(0, k), ring(0, k + 1), ring(1, k + 1)});
    mesh.indices.insert(mesh.indices.end(), {ring(0, k), ring(1, k + 1), ring(1, k)});
  }
  mesh.normals.assign(mesh.positions.size(), Eigen::Vector3f::UnitZ());
  mesh.uvs.assign(mesh.positions.size(), Eigen::Vector2f::Zero());
  return mesh;
}

// A box in the model frame: base at z = 0, centred on the z axis.
Mesh BoxMesh(float sx, float sy, float sz) {
  Mesh mesh;
  for (int i = 0; i < 8; ++i) {
    mesh.positions.emplace_back((i & 1 ? 0.5f : -0.5f) * sx, (i & 2 ? 0.5f : -0.5f) * sy,
                                i & 4 ? sz : 0.0f);
  }
  mesh.indices = {0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4,
                  2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5};
  mesh.normals.assign(mesh.positions.size(), Eigen::Vector3f::UnitZ());
  mesh.uvs.assign(mesh.positions.size(), Eigen::Vector2f::Zero());
  return mesh;
}

// A box whose base centre is at one end, so its mass lies off the z axis: near a table's edge
// it falls off for yaws that point it outwards.
Mesh LopsidedMesh() {
  Mesh mesh = BoxMesh(0.12f, 0.06f, 0.06f);
  for (Eigen::Vector3f& p : mesh.positions) p.x() += 0.06f;
  return mesh;
}

struct Bench {
  WorldConfig world;
  Catalogue catalogue;
  std::map<std::string, Mesh> meshes;
  std::map<std::string, double> cylinder_radius_m;  // models that are upright cylinders
};

void AddModel(Bench* bench, const std::string& name, Mesh mesh, double mass_kg, double friction) {
  CatalogueEntry entry;
  entry.name = name;
  entry.mesh_path = "models/" + name + ".obj";
  entry.mass_kg = mass_kg;
  entry.friction = friction;
  bench->catalogue.entries[name] = entry;
  bench->meshes[name] = std::move(mesh);
}

// An object of `model` on the table, its placement still to be given.
ObjectConfig OnTable(const std::string& name, const std::string& model) {
  ObjectConfig object;
  object.name = name;
  object.model = model;
  object.placement.table = "table";
  return object;
}

void AddFixed(Bench* bench, const std::string& name, const std::string& model, double x, double y,
              double yaw) {
  ObjectConfig object = OnTable(name, model);
  object.placement.fixed_xy_m = std::array<double, 2>{x, y};
  object.placement.fixed_yaw_rad = yaw;
  bench->world.objects.push_back(object);
}

void AddInRegion(Bench* bench, const std::string& name, const std::string& model,
                 std::array<double, 2> center_m, std::array<double, 2> size_m) {
  ObjectConfig object = OnTable(name, model);
  object.placement.region_center_m = center_m;
  object.placement.region_size_m = size_m;
  bench->world.objects.push_back(object);
}

void AddStacked(Bench* bench, const std::string& name, const std::string& model,
                const std::string& on, std::array<double, 2> offset_m, double yaw) {
  ObjectConfig object = OnTable(name, model);
  object.placement.on_object = on;
  object.placement.on_offset_m = offset_m;
  object.placement.on_yaw_rad = yaw;
  bench->world.objects.push_back(object);
}

// One turned table in the middle of the room with two fixed and six random objects.
Bench MakeBench(unsigned seed) {
  Bench bench;
  bench.world.file = "test_world.yaml";
  bench.world.seed = seed;
  TableConfig table;
  table.name = "table";
  table.yaw_rad = kTableYawRad;
  bench.world.tables.push_back(table);

  AddModel(&bench, "cup", CylinderMesh(0.04f, 0.10f), 0.25, 0.8);
  AddModel(&bench, "can", CylinderMesh(0.033f, 0.12f), 0.35, 0.6);
  AddModel(&bench, "bottle", CylinderMesh(0.035f, 0.24f, 48), 0.5, 0.7);
  AddModel(&bench, "cereal", BoxMesh(0.19f, 0.07f, 0.28f), 0.4, 0.7);
  AddModel(&bench, "block", BoxMesh(0.08f, 0.06f, 0.05f), 0.15, 0.9);
  bench.cylinder_radius_m = {{"cup", 0.04}, {"can", 0.033}, {"bottle", 0.035}};

  AddFixed(&bench, "cup", "cup", 1.1, 1.8, 0.0);
  AddFixed(&bench, "cereal_a", "cereal", 1.05, 1.69, -0.46);
  AddInRegion(&bench, "can_1", "can", {0.15, 0.15}, {0.2, 0.2});
  AddInRegion(&bench, "can_2", "can", {-0.15, 0.15}, {0.2, 0.2});
  AddInRegion(&bench, "bottle", "bottle", {0.15, -0.15}, {0.2, 0.2});
  AddInRegion(&bench, "block_1", "block", {-0.15, -0.15}, {0.2, 0.2});
  AddInRegion(&bench, "block_2", "block", {0.0, 0.0}, {0.45, 0.45});
  AddInRegion(&bench, "cup_2", "cup", {0.0, 0.0}, {0.45, 0.45});
  return bench;
}

std::unique_ptr<PhysicsWorld> Build(const Bench& bench) {
  return std::make_unique<PhysicsWorld>(bench.world, bench.catalogue, bench.meshes, kRobotRadiusM,
                                        kRobotHeightM);
}

// A point of the floor plane in the frame of the (only) table.
Eigen::Vector2d InTableFrame(const TableConfig& table, const Eigen::Vector3d& p_W) {
  const Eigen::Vector2d d(p_W.x() - table.center_m[0], p_W.y() - table.center_m[1]);
  return Eigen::Rotation2Dd(-table.yaw_rad) * d;
}

// Distance from a floor point to the table's footprint rectangle (0 inside).
double DistanceToTable(const TableConfig& table, double x, double y) {
  const Eigen::Vector2d p_T = InTableFrame(table, Eigen::Vector3d(x, y, 0));
  const double dx = std::max(0.0, std::abs(p_T.x()) - table.size_m[0] / 2);
  const double dy = std::max(0.0, std::abs(p_T.y()) - table.size_m[1] / 2);
  return std::hypot(dx, dy);
}

void ExpectThrowsWith(const std::function<void()>& action, const std::string& part) {
  try {
    action();
    FAIL() << "no InputError, expected one with '" << part << "'";
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find(part), std::string::npos) << error.what();
  }
}

TEST(PhysicsWorldTest, EveryObjectSettlesStandingOnTheTable) {
  const Bench bench = MakeBench(7);
  const auto physics = Build(bench);
  const TableConfig& table = bench.world.tables[0];
  const double top_z = table.size_m[2];
  const std::vector<SettledObject>& objects = physics->objects();
  ASSERT_EQ(objects.size(), bench.world.objects.size());
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const SettledObject& object = objects[i];
    SCOPED_TRACE(object.name);
    EXPECT_EQ(object.name, bench.world.objects[i].name);
    EXPECT_EQ(object.model, bench.world.objects[i].model);
    EXPECT_EQ(object.label_id, static_cast<int>(i) + 1);
    const Eigen::Vector3d p = object.X_WO.translation();
    EXPECT_NEAR(p.z(), top_z, 0.005);
    // The collision margin is accounted for: nothing floats on it or sinks by it.
    EXPECT_NEAR(p.z(), top_z, 0.0005);
    const Eigen::Vector2d p_T = InTableFrame(table, p);
    EXPECT_LT(std::abs(p_T.x()), table.size_m[0] / 2);
    EXPECT_LT(std::abs(p_T.y()), table.size_m[1] / 2);
    EXPECT_GT(object.X_WO.linear()(2, 2), std::cos(5.0 * kPi / 180.0));  // upright
  }
  // Fixed objects stay where the world put them.
  EXPECT_NEAR(objects[0].X_WO.translation().x(), 1.1, 0.005);
  EXPECT_NEAR(objects[0].X_WO.translation().y(), 1.8, 0.005);
  EXPECT_NEAR(objects[1].X_WO.translation().x(), 1.05, 0.005);
  EXPECT_NEAR(objects[1].X_WO.translation().y(), 1.69, 0.005);
  const Eigen::Vector3d x_axis = objects[1].X_WO.linear().col(0);
  EXPECT_NEAR(std::atan2(x_axis.y(), x_axis.x()), -0.46, 0.02);

  const SettleReport& report = physics->settle_report();
  EXPECT_GT(report.steps, 0);
  EXPECT_LT(report.steps, 20 * 240);
  EXPECT_LE(report.max_penetration_m, 0.005);
  // Upright cylinders: their axes must stay a sum of radii apart, less the allowed 5 mm.
  for (std::size_t i = 0; i < objects.size(); ++i) {
    for (std::size_t j = i + 1; j < objects.size(); ++j) {
      const auto ri = bench.cylinder_radius_m.find(objects[i].model);
      const auto rj = bench.cylinder_radius_m.find(objects[j].model);
      if (ri == bench.cylinder_radius_m.end() || rj == bench.cylinder_radius_m.end()) continue;
      const double distance =
          (objects[i].X_WO.translation() - objects[j].X_WO.translation()).head<2>().norm();
      EXPECT_GT(distance, ri->second + rj->second - 0.005)
          << objects[i].name << " " << objects[j].name;
    }
  }
}

TEST(PhysicsWorldTest, SameSeedGivesBitIdenticalPoses) {
  const Bench bench = MakeBench(11);
  const auto first = Build(bench);
  const auto second = Build(bench);
  ASSERT_EQ(first->objects().size(), second->objects().size());
  for (std::size_t i = 0; i < first->objects().size(); ++i) {
    const Eigen::Matrix4d a = first->objects()[i].X_WO.matrix();
    const Eigen::Matrix4d b = second->objects()[i].X_WO.matrix();
    for (int k = 0; k < 16; ++k) {
      EXPECT_EQ(a.data()[k], b.data()[k]) << first->objects()[i].name << " element " << k;
    }
  }
  EXPECT_EQ(first->settle_report().steps, second->settle_report().steps);
  EXPECT_EQ(first->settle_report().replacements, second->settle_report().replacements);
}

TEST(PhysicsWorldTest, DifferentSeedMovesRegionObjectsOnly) {
  const Bench bench_a = MakeBench(1);
  const Bench bench_b = MakeBench(2);
  const auto a = Build(bench_a);
  const auto b = Build(bench_b);
  for (std::size_t i = 0; i < a->objects().size(); ++i) {
    const double moved =
        (a->objects()[i].X_WO.translation() - b->objects()[i].X_WO.translation()).norm();
    if (bench_a.world.objects[i].placement.fixed_xy_m) {
      EXPECT_LT(moved, 0.005) << a->objects()[i].name;
    } else {
      EXPECT_GT(moved, 0.001) << a->objects()[i].name;
    }
  }
}

TEST(PhysicsWorldTest, ObjectsThatFallOffAreReplacedOnTheTable) {
  int replacements = 0;
  for (unsigned seed = 1; seed <= 6; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    Bench bench = MakeBench(seed);
    bench.world.objects.resize(2);
    AddModel(&bench, "lopsided", LopsidedMesh(), 0.2, 0.8);
    AddInRegion(&bench, "lopsided", "lopsided", {0.27, 0.0}, {0.01, 0.2});
    const auto physics = Build(bench);
    replacements += physics->settle_report().replacements;
    const TableConfig& table = bench.world.tables[0];
    const SettledObject& lopsided = physics->objects().back();
    // It may end up balanced near the edge, slightly tilted.
    EXPECT_NEAR(lopsided.X_WO.translation().z(), table.size_m[2], 0.005);
    const Eigen::Vector2d p_T = InTableFrame(table, lopsided.X_WO.translation());
    EXPECT_LT(std::abs(p_T.x()), table.size_m[0] / 2);
    EXPECT_LT(std::abs(p_T.y()), table.size_m[1] / 2);
  }
  EXPECT_GT(replacements, 0);
}

TEST(PhysicsWorldTest, FixedObjectThatFallsOffIsAnInputError) {
  Bench bench = MakeBench(7);
  bench.world.objects.resize(2);
  AddModel(&bench, "lopsided", LopsidedMesh(), 0.2, 0.8);
  // 2 cm in from the edge, pointing out of the table: its centre of mass is beyond the edge.
  const TableConfig& table = bench.world.tables[0];
  const Eigen::Vector2d p_W = Eigen::Vector2d(table.center_m[0], table.center_m[1]) +
                              Eigen::Rotation2Dd(table.yaw_rad) * Eigen::Vector2d(0.28, 0.0);
  AddFixed(&bench, "lopsided", "lopsided", p_W.x(), p_W.y(), table.yaw_rad);
  ExpectThrowsWith([&] { Build(bench); },
                   "test_world.yaml: objects[2] 'lopsided' (fixed placement) fell off table "
                   "'table' after settling");
}

// A box dropped on a box lies on its top, where its offset and yaw put it, turned with the
// support; a can on a region-placed block follows the block wherever it is drawn.
TEST(PhysicsWorldTest, StackedObjectsSettleOnTheirSupportsTop) {
  for (unsigned seed : {3u, 8u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    Bench bench = MakeBench(seed);
    bench.world.objects.resize(2);  // the cup and cereal_a, fixed
    AddFixed(&bench, "block_low", "block", 1.25, 1.95, 0.3);
    AddStacked(&bench, "block_top", "block", "block_low", {0.01, -0.005}, 0.2);
    AddInRegion(&bench, "block_free", "block", {-0.15, -0.15}, {0.2, 0.2});
    AddStacked(&bench, "can_on_block", "can", "block_free", {0.0, 0.0}, 0.0);
    const auto physics = Build(bench);
    const std::vector<SettledObject>& objects = physics->objects();
    const double top_z = bench.world.tables[0].size_m[2];
    for (const auto& [upper, lower] : {std::pair{3, 2}, std::pair{5, 4}}) {
      SCOPED_TRACE(objects[upper].name);
      const RigidTransform& X_WL = objects[lower].X_WO;
      EXPECT_NEAR(X_WL.translation().z(), top_z, 0.001);
      // The block is 5 cm high: the upper object's base lies on its top.
      EXPECT_NEAR(objects[upper].X_WO.translation().z(), top_z + 0.05, 0.002);
      EXPECT_GT(objects[upper].X_WO.linear()(2, 2), std::cos(5.0 * kPi / 180.0));
    }
    const Eigen::Vector3d offset_L =
        objects[2].X_WO.inverse() * objects[3].X_WO.translation();
    EXPECT_NEAR(offset_L.x(), 0.01, 0.003);
    EXPECT_NEAR(offset_L.y(), -0.005, 0.003);
    const Eigen::Vector3d x_axis = objects[3].X_WO.linear().col(0);
    EXPECT_NEAR(std::atan2(x_axis.y(), x_axis.x()), 0.5, 0.02);
    EXPECT_NEAR((objects[5].X_WO.translation() - objects[4].X_WO.translation()).head<2>().norm(),
                0.0, 0.003);
  }
}

TEST(PhysicsWorldTest, StackedObjectThatSlidesOffIsAnInputError) {
  Bench bench = MakeBench(7);
  bench.world.objects.resize(2);
  AddFixed(&bench, "block_low", "block", 1.25, 1.95, 0.0);
  // The cereal box's centre of mass 6 cm beyond the block's 4 cm half-length: it tips off.
  AddStacked(&bench, "cereal_top", "cereal", "block_low", {0.1, 0.0}, 0.0);
  ExpectThrowsWith([&] { Build(bench); },
                   "test_world.yaml: objects[3] 'cereal_top' (on 'block_low') does not stay on "
                   "object 'block_low' (slid off or toppled) after settling");
  bench.world.objects.back().placement.on_object = "no_such_object";
  ExpectThrowsWith([&] { Build(bench); },
                   "test_world.yaml: objects[3] 'cereal_top': on: no object 'no_such_object' "
                   "before it to stand on");
}

TEST(PhysicsWorldTest, MoveIntoTheTableStopsOutsideItsInflatedFootprint) {
  const Bench bench = MakeBench(7);
  const auto physics = Build(bench);
  const TableConfig& table = bench.world.tables[0];
  const BasePose2d from{1.1, 0.5, kPi / 2};
  const BasePose2d goal{1.1, 1.8, 0.0};
  const BaseMotion result = physics->MoveBase(from, goal);
  EXPECT_FALSE(result.reached);
  EXPECT_NE(result.message.find("base would hit table 'table' at ("), std::string::npos)
      << result.message;
  const double clearance = DistanceToTable(table, result.final_pose.x_m, result.final_pose.y_m);
  EXPECT_GE(clearance, kRobotRadiusM - 1e-6);
  EXPECT_LT(clearance, kRobotRadiusM + 0.011);  // stopped within one 1 cm step of touching
  EXPECT_NEAR(result.final_pose.x_m, 1.1, 1e-12);
  EXPECT_DOUBLE_EQ(result.final_pose.yaw_rad, from.yaw_rad);
  EXPECT_FALSE(physics->BaseCollides(result.final_pose));
}

TEST(PhysicsWorldTest, FreeMoveReachesTheGoal) {
  const Bench bench = MakeBench(7);
  const auto physics = Build(bench);
  const BasePose2d goal{0.4, 3.2, 1.0};
  const BaseMotion result = physics->MoveBase({0.4, 0.4, 0.0}, goal);
  EXPECT_TRUE(result.reached) << result.message;
  EXPECT_EQ(result.final_pose.x_m, goal.x_m);
  EXPECT_EQ(result.final_pose.y_m, goal.y_m);
  EXPECT_EQ(result.final_pose.yaw_rad, goal.yaw_rad);
}

TEST(PhysicsWorldTest, GoalOutsideTheRoomHitsTheWall) {
  const Bench bench = MakeBench(7);
  const auto physics = Build(bench);
  const BaseMotion result = physics->MoveBase({0.5, 1.0, 0.0}, {-1.0, 1.0, 0.0});
  EXPECT_FALSE(result.reached);
  EXPECT_NE(result.message.find("the wall at x = 0 m"), std::string::npos) << result.message;
  EXPECT_GE(result.final_pose.x_m, kRobotRadiusM);
  EXPECT_LT(result.final_pose.x_m, kRobotRadiusM + 0.011);
}

TEST(PhysicsWorldTest, BaseCollidesWithWallsAndTablesNotTheFloor) {
  const Bench bench = MakeBench(7);
  const auto physics = Build(bench);
  EXPECT_TRUE(physics->BaseCollides({0.05, 1.8, 0.0}));  // inside the wall at x = 0
  EXPECT_TRUE(physics->BaseCollides({1.8, 3.5, 0.0}));   // against the wall at y = 3.6
  EXPECT_TRUE(physics->BaseCollides({1.1, 1.8, 0.0}));   // under the table
  EXPECT_FALSE(physics->BaseCollides({0.4, 0.4, 2.0}));  // the start corner
  EXPECT_FALSE(physics->BaseCollides({1.9, 1.4, 0.0}));
}

TEST(PhysicsWorldTest, RegionOffTheTableIsAnInputError) {
  Bench bench = MakeBench(7);
  bench.world.objects[2].placement.region_center_m = {0.25, 0.0};
  ExpectThrowsWith([&] { Build(bench); },
                   "test_world.yaml: objects[2] 'can_1': placement region extends beyond table "
                   "'table'");
}

TEST(PhysicsWorldTest, FixedSpotOffTheTableIsAnInputError) {
  Bench bench = MakeBench(7);
  bench.world.objects[0].placement.fixed_xy_m = std::array<double, 2>{0.5, 0.5};
  ExpectThrowsWith([&] { Build(bench); },
                   "test_world.yaml: objects[0] 'cup': fixed position (0.50, 0.50) is not on "
                   "table 'table'");
}

TEST(PhysicsWorldTest, FullRegionIsAnInputError) {
  Bench bench = MakeBench(7);
  bench.world.objects.resize(2);
  AddInRegion(&bench, "block_a", "block", {0.2, -0.2}, {0.01, 0.01});
  AddInRegion(&bench, "block_b", "block", {0.2, -0.2}, {0.01, 0.01});
  ExpectThrowsWith([&] { Build(bench); },
                   "test_world.yaml: objects[3] 'block_b': no free spot in its region on table "
                   "'table'");
}

TEST(PhysicsWorldTest, OverlappingFixedObjectsAreAnInputError) {
  Bench bench = MakeBench(7);
  bench.world.objects[1].placement.fixed_xy_m = std::array<double, 2>{1.11, 1.8};
  ExpectThrowsWith([&] { Build(bench); },
                   "test_world.yaml: objects[1] 'cereal_a' (fixed placement) overlaps object 'cup'");
}

// The shipped room, once worlds/homemate_room.yaml, the catalogue and the meshes exist.
TEST(PhysicsWorldTest, ShippedRoomSettles) {
  const char* source_dir = std::getenv("COGREC_SOURCE_DIR");
  const std::string world_path =
      std::string(source_dir ? source_dir : ".") + "/worlds/homemate_room.yaml";
  if (!std::filesystem::exists(world_path)) {
    GTEST_SKIP() << world_path << " does not exist yet";
  }
  const WorldConfig world = LoadWorldConfig(world_path);
  if (!std::filesystem::exists(world.catalogue_path)) {
    GTEST_SKIP() << world.catalogue_path << " does not exist yet";
  }
  const Catalogue catalogue = LoadCatalogue(world.catalogue_path);
  std::map<std::string, Mesh> meshes;
  for (const ObjectConfig& object : world.objects) {
    const std::string& mesh_path = catalogue.Get(object.model, world.file).mesh_path;
    if (!std::filesystem::exists(mesh_path)) GTEST_SKIP() << mesh_path << " does not exist yet";
    meshes.emplace(object.model, LoadMesh(mesh_path));
  }
  const RobotModel robot = RobotModel::Load(world.robot.urdf_path);
  const PhysicsWorld physics(world, catalogue, meshes, robot.base_radius_m(), robot.height_m());
  ASSERT_EQ(physics.objects().size(), world.objects.size());
  const TableConfig& table = world.tables.at(0);
  for (const SettledObject& object : physics.objects()) {
    EXPECT_NEAR(object.X_WO.translation().z(), table.size_m[2], 0.005) << object.name;
  }
  EXPECT_LE(physics.settle_report().max_penetration_m, 0.005);
  const BasePose2d start{world.robot.start_x_m, world.robot.start_y_m, world.robot.start_yaw_rad};
  EXPECT_FALSE(physics.BaseCollides(start));
}

}  // namespace
}  // namespace cogrec::sim
