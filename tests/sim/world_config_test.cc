#include "sim/world_config.h"
#include "sim/world_writer.h"

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "core/input_error.h"
#include "sim/catalogue.h"

namespace cogrec::sim {
namespace {

namespace fs = std::filesystem;

constexpr double kRadPerDeg = std::numbers::pi / 180.0;

// The models of models/catalogue.yaml, with their roles.
const std::vector<std::pair<std::string, std::string>> kAllModels = {
    {"yellow_cup", "target"},      {"red_can", "target"},        {"green_bottle", "target"},
    {"blue_box", "target"},        {"white_bowl", "target"},     {"orange_jar", "target"},
    {"purple_prism", "target"},    {"cereal_box_a", "occluder"}, {"cereal_box_b", "occluder"},
    {"tall_bottle_a", "occluder"}, {"tall_bottle_b", "occluder"}};

// A small valid world; tests break one thing in it at a time.
constexpr const char* kWorld = R"(seed: 3
catalogue: ../models/catalogue.yaml
room: {width_m: 2.2, length_m: 3.6, floor_rgb: [0.5, 0.5, 0.5]}
tables:
  - name: table
    center_m: [1.1, 1.8]
    size_m: [0.6, 0.6, 0.73]
    yaw_deg: 0
objects:
  - model: yellow_cup
    table: table
    xy_m: [1.1, 1.8]
    yaw_deg: 90
  - model: red_can
    name: can_left
    table: table
    region: {center_m: [0.15, -0.15], size_m: [0.2, 0.2]}
ambient: 0.2
lights:
  - {position_m: [1.1, 1.8, 2.3], intensity: 1.0, rgb: [1, 1, 1]}
robot:
  urdf: ../models/robot/homemate.urdf
  start: {x_m: 0.4, y_m: 0.4, yaw_deg: 63.4}
  tilt_deg: -18
)";

// A scratch tree like the source tree: worlds/, models/catalogue.yaml with empty mesh files, and
// models/robot/homemate.urdf. Only the files' existence matters to the loaders.
class WorldConfigTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("cogrec_world_config_test_" + std::string(info->test_suite_name()) + "_" +
            info->name() + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    WriteCatalogue({{"yellow_cup", "target"}, {"red_can", "target"}, {"cereal_box_a", "occluder"}});
    Write("models/robot/homemate.urdf", "<robot name='stub'/>\n");
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string Write(const std::string& relative, const std::string& text) {
    const fs::path path = dir_ / relative;
    fs::create_directories(path.parent_path());
    std::ofstream(path) << text;
    return path.string();
  }

  void WriteCatalogue(const std::vector<std::pair<std::string, std::string>>& models) {
    std::string text = "objects:\n";
    for (const auto& [name, role] : models) {
      Write("models/" + name + "/" + name + ".obj", "");
      text += "  " + name + ":\n    mesh: " + name + "/" + name + ".obj\n    role: " + role +
              "\n    mass_kg: 0.2\n    found_on: [table]\n";
    }
    Write("models/catalogue.yaml", text);
  }

  // Writes worlds/world.yaml and returns its path.
  std::string WriteWorld(const std::string& text) { return Write("worlds/world.yaml", text); }

  // `kWorld` with `from` replaced by `to` (which must occur in it).
  static std::string Changed(const std::string& from, const std::string& to) {
    std::string text = kWorld;
    const auto at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    return text;
  }

  // The message of the InputError that loading `text` as worlds/world.yaml throws.
  std::string ErrorOf(const std::string& text) {
    const std::string path = WriteWorld(text);
    try {
      LoadWorldConfig(path);
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  }

  std::string World() const { return (dir_ / "worlds/world.yaml").string(); }
  std::string CataloguePath() const { return (dir_ / "models/catalogue.yaml").string(); }

  fs::path dir_;
};

TEST_F(WorldConfigTest, ValidWorldLoads) {
  const WorldConfig world = LoadWorldConfig(WriteWorld(kWorld));
  EXPECT_EQ(world.file, World());
  EXPECT_EQ(world.catalogue_path, CataloguePath());
  EXPECT_EQ(world.seed, 3u);
  EXPECT_EQ(world.room.width_m, 2.2);
  EXPECT_EQ(world.room.wall_height_m, RoomConfig{}.wall_height_m);
  EXPECT_EQ(world.room.floor_rgb, (std::array<double, 3>{0.5, 0.5, 0.5}));

  ASSERT_EQ(world.tables.size(), 1u);
  EXPECT_EQ(world.tables[0].name, "table");
  EXPECT_EQ(world.tables[0].size_m[2], 0.73);
  EXPECT_EQ(world.tables[0].top_thickness_m, 0.03);

  ASSERT_EQ(world.objects.size(), 2u);
  const ObjectConfig& cup = world.objects[0];
  EXPECT_EQ(cup.name, "yellow_cup") << "the name defaults to the model";
  EXPECT_EQ(cup.placement.table, "table");
  ASSERT_TRUE(cup.placement.fixed_xy_m.has_value());
  EXPECT_EQ(*cup.placement.fixed_xy_m, (std::array<double, 2>{1.1, 1.8}));
  EXPECT_NEAR(cup.placement.fixed_yaw_rad, std::numbers::pi / 2, 1e-12);
  const ObjectConfig& can = world.objects[1];
  EXPECT_EQ(can.name, "can_left");
  EXPECT_EQ(can.model, "red_can");
  EXPECT_FALSE(can.placement.fixed_xy_m.has_value());
  EXPECT_EQ(can.placement.region_center_m, (std::array<double, 2>{0.15, -0.15}));
  EXPECT_EQ(can.placement.region_size_m, (std::array<double, 2>{0.2, 0.2}));

  EXPECT_EQ(world.ambient, 0.2);
  ASSERT_EQ(world.lights.size(), 1u);
  EXPECT_EQ(world.lights[0].position_m[2], 2.3);

  EXPECT_EQ(world.robot.urdf_path, (dir_ / "models/robot/homemate.urdf").string());
  EXPECT_EQ(world.robot.start_x_m, 0.4);
  EXPECT_NEAR(world.robot.start_yaw_rad, 63.4 * kRadPerDeg, 1e-12);
  EXPECT_EQ(world.robot.start_pan_rad, 0.0);
  EXPECT_NEAR(world.robot.start_tilt_rad, -18.0 * kRadPerDeg, 1e-12);
  EXPECT_FALSE(world.kinect.ideal);
}

TEST_F(WorldConfigTest, MalformedYamlNamesFileAndLine) {
  const std::string error = ErrorOf("seed: 3\nroom: {width_m: 2.2\ntables: []\n");
  EXPECT_EQ(error.rfind(World() + ":3: invalid YAML: ", 0), 0u) << error;
}

TEST_F(WorldConfigTest, UnknownTopLevelKeyListsValidKeys) {
  EXPECT_EQ(ErrorOf(Changed("seed: 3", "sed: 3")),
            World() + ": sed: unknown key (valid keys here: ambient, catalogue, kinect, lights, "
                      "objects, robot, room, seed, tables)");
}

TEST_F(WorldConfigTest, UnknownNestedKeysNameTheirPath) {
  EXPECT_EQ(ErrorOf(Changed("    yaw_deg: 0\n", "    colour: red\n")),
            World() + ": tables[0].colour: unknown key (valid keys here: center_m, name, rgb, "
                      "size_m, top_thickness_m, yaw_deg)");
  EXPECT_EQ(ErrorOf(Changed("size_m: [0.2, 0.2]", "size: [0.2, 0.2]")),
            World() + ": objects[1].region.size: unknown key (valid keys here: center_m, size_m)");
  EXPECT_EQ(ErrorOf(Changed("yaw_deg: 63.4", "heading_deg: 63.4")),
            World() + ": robot.start.heading_deg: unknown key (valid keys here: x_m, y_m, "
                      "yaw_deg)");
}

TEST_F(WorldConfigTest, MisspeltRequiredKeyIsReportedAsUnknown) {
  EXPECT_EQ(ErrorOf(Changed("  - model: yellow_cup", "  - modle: yellow_cup")),
            World() + ": objects[0].modle: unknown key (valid keys here: model, name, offset_m, on, "
                      "region, table, xy_m, yaw_deg)");
}

TEST_F(WorldConfigTest, WrongTypes) {
  EXPECT_EQ(ErrorOf(Changed("[0.6, 0.6, 0.73]", "[0.6, -0.6, 0.73]")),
            World() + ": tables[0].size_m: must be 3 positive numbers, got [0.6, -0.6, 0.73]");
  EXPECT_EQ(ErrorOf(Changed("[0.6, 0.6, 0.73]", "big")),
            World() + ": tables[0].size_m: must be 3 positive numbers, got big");
  EXPECT_EQ(ErrorOf(Changed("seed: 3", "seed: three")),
            World() + ": seed: must be a whole number, got three");
  EXPECT_EQ(ErrorOf(Changed("floor_rgb: [0.5, 0.5, 0.5]", "floor_rgb: [1.2, 0.5, 0.5]")),
            World() + ": room.floor_rgb: must be 3 numbers in [0, 1], got [1.2, 0.5, 0.5]");
  EXPECT_EQ(ErrorOf(Changed("width_m: 2.2", "width_m: 0")),
            World() + ": room.width_m: must be a positive number, got 0");
}

TEST_F(WorldConfigTest, TableMustLieInsideTheRoom) {
  EXPECT_EQ(ErrorOf(Changed("center_m: [1.1, 1.8]", "center_m: [2.0, 1.8]")),
            World() + ": tables[0]: table 'table' (0.6 x 0.6 m) must lie fully inside the room "
                      "(x in [0, 2.2], y in [0, 3.6] m); its corner (2.3, 1.5) is outside");
  // 5 cm from the wall square-on, but a corner crosses it when turned by 45 degrees.
  const std::string near_wall =
      Changed("center_m: [1.1, 1.8]", "center_m: [1.1, 0.35]");
  const std::string objects_moved = [&] {
    std::string text = near_wall;
    text.replace(text.find("xy_m: [1.1, 1.8]"), 16, "xy_m: [1.1, 0.35]");
    return text;
  }();
  EXPECT_EQ(ErrorOf(objects_moved), "no error");
  std::string turned = objects_moved;
  turned.replace(turned.find("    yaw_deg: 0\n"), 15, "    yaw_deg: 45\n");
  const std::string error = ErrorOf(turned);
  EXPECT_EQ(error.rfind(World() + ": tables[0]: table 'table' (0.6 x 0.6 m) must lie fully "
                                  "inside the room",
                        0),
            0u)
      << error;
}

TEST_F(WorldConfigTest, TopThicknessBelowHeight) {
  EXPECT_EQ(ErrorOf(Changed("    yaw_deg: 0\n", "    top_thickness_m: 0.8\n")),
            World() + ": tables[0].top_thickness_m: must be less than the table's height "
                      "(size_m[2] = 0.73), got 0.8");
}

TEST_F(WorldConfigTest, TableNamesAreUniqueAndNonEmpty) {
  const std::string table = "  - name: table\n    center_m: [1.1, 1.8]\n    size_m: [0.6, 0.6, "
                            "0.73]\n";
  EXPECT_EQ(ErrorOf(Changed("tables:\n", "tables:\n" + table)),
            World() + ": tables[1].name: 'table' is already used by tables[0]");
  EXPECT_EQ(ErrorOf(Changed("  - name: table\n", "  - name: ''\n")),
            World() + ": tables[0].name: must be a non-empty name");
}

TEST_F(WorldConfigTest, LightsAreCheckedAndRequired) {
  EXPECT_EQ(ErrorOf(Changed("intensity: 1.0", "intensity: -1")),
            World() + ": lights[0].intensity: must be zero or positive, got -1");
  EXPECT_EQ(ErrorOf(Changed("[1.1, 1.8, 2.3]", "[1.1, 1.8, 3]")),
            World() + ": lights[0].position_m: must be inside the room (x in [0, 2.2], y in [0, "
                      "3.6], z in [0, 2.4] m), got [1.1, 1.8, 3]");
  EXPECT_EQ(ErrorOf(Changed("  - {position_m: [1.1, 1.8, 2.3], intensity: 1.0, rgb: [1, 1, 1]}\n",
                            "  []\n")),
            World() + ": lights: must list at least one light");
  EXPECT_EQ(ErrorOf(Changed("ambient: 0.2", "ambient: -0.1")),
            World() + ": ambient: must be zero or positive, got -0.1");
}

TEST_F(WorldConfigTest, MissingFilesAreNamed) {
  EXPECT_EQ(ErrorOf(Changed("../models/catalogue.yaml", "../models/nope.yaml")),
            World() + ": catalogue: file not found: " + (dir_ / "models/nope.yaml").string());
  EXPECT_EQ(ErrorOf(Changed("robot/homemate.urdf", "robot/nope.urdf")),
            World() + ": robot.urdf: file not found: " +
                (dir_ / "models/robot/nope.urdf").string());
  fs::remove(dir_ / "models/red_can/red_can.obj");
  EXPECT_EQ(ErrorOf(kWorld), CataloguePath() + ": objects.red_can.mesh: file not found: " +
                                 (dir_ / "models/red_can/red_can.obj").string());
}

TEST_F(WorldConfigTest, ModelMustBeInTheCatalogue) {
  EXPECT_EQ(ErrorOf(Changed("model: red_can", "model: red_cup")),
            World() + ": objects[1].model: unknown model 'red_cup' (catalogue " + CataloguePath() +
                " has: cereal_box_a, red_can, yellow_cup)");
}

TEST_F(WorldConfigTest, TableMustExist) {
  EXPECT_EQ(ErrorOf(Changed("    table: table\n    xy_m", "    table: desk\n    xy_m")),
            World() + ": objects[0].table: unknown table 'desk' (tables in this world: table)");
}

TEST_F(WorldConfigTest, ExactlyOneOfFixedSpotOrRegion) {
  const std::string both =
      "    xy_m: [1.1, 1.8]\n    region: {center_m: [0, 0], size_m: [0.1, 0.1]}\n";
  EXPECT_EQ(ErrorOf(Changed("    xy_m: [1.1, 1.8]\n", both)),
            World() + ": objects[0]: needs exactly one of xy_m (a fixed spot) or region (a random "
                      "spot), got both");
  EXPECT_EQ(ErrorOf(Changed("    xy_m: [1.1, 1.8]\n", "")),
            World() + ": objects[0]: needs exactly one of xy_m (a fixed spot) or region (a random "
                      "spot), got neither");
  EXPECT_EQ(ErrorOf(Changed("    region:", "    yaw_deg: 10\n    region:")),
            World() + ": objects[1].yaw_deg: applies only with xy_m, not with region");
}

// `on:` stacks an object on one named before it; its table is its support's.
TEST_F(WorldConfigTest, StackedObjectsNameTheirSupport) {
  const std::string stacked =
      "  - {model: cereal_box_a, name: box_on_can, on: can_left, offset_m: [0.01, -0.02], "
      "yaw_deg: 30}\n";
  const WorldConfig world = LoadWorldConfig(WriteWorld(Changed("ambient:", stacked + "ambient:")));
  ASSERT_EQ(world.objects.size(), 3u);
  const ObjectPlacement& placement = world.objects[2].placement;
  EXPECT_TRUE(placement.Stacked());
  EXPECT_EQ(placement.on_object, "can_left");
  EXPECT_EQ(placement.table, "table");
  EXPECT_EQ(placement.on_offset_m, (std::array<double, 2>{0.01, -0.02}));
  EXPECT_NEAR(placement.on_yaw_rad, std::numbers::pi / 6, 1e-12);
  EXPECT_FALSE(world.objects[0].placement.Stacked());
  // Written back, it reads the same.
  const std::string copy = (dir_ / "worlds/copy.yaml").string();
  WriteWorldFile(world, copy);
  const ObjectPlacement again = LoadWorldConfig(copy).objects[2].placement;
  EXPECT_EQ(again.on_object, "can_left");
  EXPECT_EQ(again.on_offset_m, placement.on_offset_m);
  EXPECT_NEAR(again.on_yaw_rad, placement.on_yaw_rad, 1e-9);

  EXPECT_EQ(ErrorOf(Changed("ambient:", "  - {model: cereal_box_a, on: shelf}\nambient:")),
            World() + ": objects[2].on: no object 'shelf' before this one (the support must come "
                      "earlier in objects; earlier: yellow_cup, can_left)");
  EXPECT_EQ(ErrorOf(Changed("ambient:", "  - {model: cereal_box_a, on: can_left, table: table}\n"
                                        "ambient:")),
            World() + ": objects[2].table: does not go with on: a stacked object stands where "
                      "its support does");
  EXPECT_EQ(ErrorOf(Changed("    xy_m: [1.1, 1.8]\n", "    xy_m: [1.1, 1.8]\n    offset_m: [0, 0]\n")),
            World() + ": objects[0].offset_m: applies only with on (a stacked object)");
}

TEST_F(WorldConfigTest, FixedSpotMustBeOnTheTableTop) {
  EXPECT_EQ(ErrorOf(Changed("xy_m: [1.1, 1.8]", "xy_m: [1.5, 1.8]")),
            World() + ": objects[0].xy_m: must lie on the top of table 'table' (0.6 x 0.6 m) "
                      "centred at [1.1, 1.8], got [1.5, 1.8]");
  // On a table turned by 45 degrees, (+0.38, 0) from the centre is on the top and (+0.28, +0.28)
  // is off it, the other way round from a square-on table.
  const std::string turned = Changed("    yaw_deg: 0\n", "    yaw_deg: 45\n");
  auto with_cup_at = [&](const std::string& xy) {
    std::string text = turned;
    text.replace(text.find("xy_m: [1.1, 1.8]"), 16, "xy_m: " + xy);
    return text;
  };
  EXPECT_EQ(ErrorOf(with_cup_at("[1.48, 1.8]")), "no error");
  EXPECT_EQ(ErrorOf(with_cup_at("[1.38, 2.08]")),
            World() + ": objects[0].xy_m: must lie on the top of table 'table' (0.6 x 0.6 m) "
                      "centred at [1.1, 1.8], got [1.38, 2.08]");
}

TEST_F(WorldConfigTest, RegionMustBeOnTheTableTop) {
  EXPECT_EQ(ErrorOf(Changed("center_m: [0.15, -0.15]", "center_m: [0.25, -0.15]")),
            World() + ": objects[1].region: must lie inside the top of table 'table' (0.6 x 0.6 "
                      "m), i.e. within x in [-0.3, 0.3], y in [-0.3, 0.3] m of its centre; it "
                      "spans x in [0.15, 0.35], y in [-0.25, -0.05]");
  EXPECT_EQ(ErrorOf(Changed("size_m: [0.2, 0.2]", "size_m: [0.2, 0]")),
            World() + ": objects[1].region.size_m: must be 2 positive numbers, got [0.2, 0]");
}

TEST_F(WorldConfigTest, ObjectNamesAreUnique) {
  const std::string second_cup = "  - model: yellow_cup\n    table: table\n    xy_m: [1.2, 1.8]\n";
  EXPECT_EQ(ErrorOf(Changed("ambient:", second_cup + "ambient:")),
            World() + ": objects[2].name: 'yellow_cup' is already used by objects[0] (names "
                      "default to the model; give each a unique name)");
}

TEST_F(WorldConfigTest, RobotStartMustBeInsideTheRoom) {
  EXPECT_EQ(ErrorOf(Changed("x_m: 0.4", "x_m: 2.5")),
            World() + ": robot.start.x_m: must be inside the room (0 < x_m < 2.2), got 2.5");
  EXPECT_EQ(ErrorOf(Changed("y_m: 0.4", "y_m: -0.1")),
            World() + ": robot.start.y_m: must be inside the room (0 < y_m < 3.6), got -0.1");
  EXPECT_EQ(ErrorOf(Changed("  start: {x_m: 0.4, y_m: 0.4, yaw_deg: 63.4}\n", "")),
            World() + ": robot.start: is required but missing");
}

TEST_F(WorldConfigTest, KinectOverrides) {
  const WorldConfig world = LoadWorldConfig(WriteWorld(
      std::string(kWorld) + "kinect: {ideal: true, near_mode: true, depth_focal_px: 575}\n"));
  EXPECT_TRUE(world.kinect.ideal);
  EXPECT_TRUE(world.kinect.near_mode);
  EXPECT_EQ(world.kinect.depth_focal_px, 575.0);
  EXPECT_EQ(world.kinect.rgb_focal_px, KinectParams{}.rgb_focal_px);
  EXPECT_EQ(world.kinect.MinRangeM(), 0.4);
}

// The fitted profile, and a key beside it that overrides it; written back (as a study writes each
// drawn world for its trials), every Kinect field reads the same.
TEST_F(WorldConfigTest, KinectProfileAndEveryKinectFieldWrittenBack) {
  const WorldConfig world = LoadWorldConfig(WriteWorld(
      std::string(kWorld) + "kinect: {profile: mosd_fitted, shadow_fill_px: 2, rgb_gamma: 2.0}\n"));
  const KinectParams& k = world.kinect;
  EXPECT_EQ(k.disparity_noise_px, 0.05);
  EXPECT_EQ(k.disparity_noise_correlation_px, 1.2);
  EXPECT_EQ(k.lateral_noise_a_px, 0.0);
  EXPECT_EQ(k.lateral_noise_b_px, 0.0);
  EXPECT_TRUE(k.registration_gap_fill);
  EXPECT_EQ(k.shadow_fill_px, 2);
  EXPECT_EQ(k.rgb_gamma, 2.0);
  const std::string copy = (dir_ / "worlds/copy.yaml").string();
  WriteWorldFile(world, copy);
  const KinectParams again = LoadWorldConfig(copy).kinect;
#define COGREC_EXPECT_SAME_FIELD(field) EXPECT_EQ(again.field, k.field) << #field
  COGREC_EXPECT_SAME_FIELD(width);
  COGREC_EXPECT_SAME_FIELD(height);
  COGREC_EXPECT_SAME_FIELD(frame_rate_hz);
  COGREC_EXPECT_SAME_FIELD(depth_focal_px);
  COGREC_EXPECT_SAME_FIELD(rgb_focal_px);
  COGREC_EXPECT_SAME_FIELD(near_mode);
  COGREC_EXPECT_SAME_FIELD(min_range_m);
  COGREC_EXPECT_SAME_FIELD(max_range_m);
  COGREC_EXPECT_SAME_FIELD(near_min_range_m);
  COGREC_EXPECT_SAME_FIELD(near_max_range_m);
  COGREC_EXPECT_SAME_FIELD(baseline_m);
  COGREC_EXPECT_SAME_FIELD(disparity_subpixels);
  COGREC_EXPECT_SAME_FIELD(disparity_offset);
  COGREC_EXPECT_SAME_FIELD(axial_noise_a_m);
  COGREC_EXPECT_SAME_FIELD(axial_noise_b);
  COGREC_EXPECT_SAME_FIELD(axial_noise_c_m);
  COGREC_EXPECT_SAME_FIELD(axial_noise_grazing);
  COGREC_EXPECT_SAME_FIELD(disparity_noise_px);
  COGREC_EXPECT_SAME_FIELD(disparity_noise_correlation_px);
  COGREC_EXPECT_SAME_FIELD(lateral_noise_a_px);
  COGREC_EXPECT_SAME_FIELD(lateral_noise_b_px);
  COGREC_EXPECT_SAME_FIELD(max_incidence_deg);
  COGREC_EXPECT_SAME_FIELD(shadow_fill_px);
  COGREC_EXPECT_SAME_FIELD(registration_gap_fill);
  COGREC_EXPECT_SAME_FIELD(rgb_target_level);
  COGREC_EXPECT_SAME_FIELD(rgb_max_gain);
  COGREC_EXPECT_SAME_FIELD(rgb_shot_noise);
  COGREC_EXPECT_SAME_FIELD(rgb_read_noise);
  COGREC_EXPECT_SAME_FIELD(rgb_gamma);
  COGREC_EXPECT_SAME_FIELD(ideal);
#undef COGREC_EXPECT_SAME_FIELD
}

TEST_F(WorldConfigTest, KinectOverridesAreChecked) {
  const auto with = [](const std::string& kinect) {
    return std::string(kWorld) + "kinect: " + kinect + "\n";
  };
  EXPECT_EQ(ErrorOf(with("{max_incidence_deg: 95}")),
            World() + ": kinect.max_incidence_deg: must be in (0, 90], got 95");
  EXPECT_EQ(ErrorOf(with("{max_range_m: 0.4}")),
            World() + ": kinect.max_range_m: must be greater than min_range_m (0.45), got 0.4");
  EXPECT_EQ(ErrorOf(with("{rgb_max_gain: 0.5}")),
            World() + ": kinect.rgb_max_gain: must be at least 1, got 0.5");
  EXPECT_EQ(ErrorOf(with("{axial_noise_a_m: -0.001}")),
            World() + ": kinect.axial_noise_a_m: must be zero or positive, got -0.001");
  EXPECT_EQ(ErrorOf(with("{disparity_noise_correlation_px: 0}")),
            World() + ": kinect.disparity_noise_correlation_px: must be in (0, 10], got 0");
  EXPECT_EQ(ErrorOf(with("{disparity_noise_px: -0.05}")),
            World() + ": kinect.disparity_noise_px: must be zero or positive, got -0.05");
  EXPECT_EQ(ErrorOf(with("{width: 0}")),
            World() + ": kinect.width: must be a positive whole number, got 0");
  EXPECT_EQ(ErrorOf(with("{ideal: maybe}")),
            World() + ": kinect.ideal: must be true or false, got maybe");
  EXPECT_EQ(ErrorOf(with("{focal_px: 580}")),
            World() + ": kinect.focal_px: unknown key (valid keys here: axial_noise_a_m, "
                      "axial_noise_b, axial_noise_c_m, axial_noise_grazing, baseline_m, "
                      "depth_focal_px, disparity_noise_correlation_px, disparity_noise_px, "
                      "disparity_offset, disparity_subpixels, frame_rate_hz, "
                      "height, ideal, lateral_noise_a_px, lateral_noise_b_px, max_incidence_deg, "
                      "max_range_m, min_range_m, near_max_range_m, near_min_range_m, near_mode, "
                      "profile, registration_gap_fill, rgb_focal_px, rgb_gamma, rgb_max_gain, rgb_read_noise, rgb_shot_noise, "
                      "rgb_target_level, shadow_fill_px, width)");
  EXPECT_EQ(ErrorOf(with("{shadow_fill_px: 17}")),
            World() + ": kinect.shadow_fill_px: must be 0 to 16 pixels, got 17");
}

// Catalogue rules, seen through the world that loads it.
TEST_F(WorldConfigTest, CatalogueEntriesAreChecked) {
  const auto catalogue_with = [&](const std::string& entry) {
    Write("models/catalogue.yaml",
          "objects:\n  yellow_cup:\n    mesh: yellow_cup/yellow_cup.obj\n" + entry);
    return ErrorOf(kWorld);
  };
  const std::string where = CataloguePath() + ": objects.yellow_cup.";
  EXPECT_EQ(catalogue_with("    role: obstacle\n    mass_kg: 0.1\n    found_on: [table]\n"),
            where + "role: unknown value 'obstacle' (valid: target, occluder)");
  EXPECT_EQ(catalogue_with("    mass_kg: 0.1\n    found_on: [table]\n"),
            where + "role: is required but missing");
  EXPECT_EQ(catalogue_with("    role: target\n    mass_kg: -0.1\n    found_on: [table]\n"),
            where + "mass_kg: must be a positive number, got -0.1");
  EXPECT_EQ(catalogue_with("    role: target\n    mass_kg: 0.1\n    found_on: []\n"),
            where + "found_on: must be a non-empty list of names, got []");
  EXPECT_EQ(catalogue_with("    role: target\n    mass_kg: 0.1\n    found_on: [table]\n"
                           "    collision: box\n"),
            where + "collision: unknown value 'box' (valid: convex_hull)");
  EXPECT_EQ(catalogue_with("    role: target\n    mass_kg: 0.1\n    found_on: [table]\n"
                           "    colour: yellow\n"),
            where + "colour: unknown key (valid keys here: collision, description, found_on, "
                    "friction, mass_kg, mesh, role)");
  Write("models/catalogue.yaml", "objects: {}\n");
  EXPECT_EQ(ErrorOf(kWorld), CataloguePath() + ": objects: must list at least one model");
}

TEST_F(WorldConfigTest, CatalogueEntryDefaults) {
  const Catalogue catalogue = LoadCatalogue(CataloguePath());
  ASSERT_EQ(catalogue.entries.size(), 3u);
  const CatalogueEntry& box = catalogue.Get("cereal_box_a", "test");
  EXPECT_EQ(box.role, CatalogueEntry::Role::kOccluder);
  EXPECT_EQ(box.friction, 0.8);
  EXPECT_EQ(box.collision, "convex_hull");
  EXPECT_EQ(box.found_on, std::vector<std::string>{"table"});
  EXPECT_EQ(box.mesh_path, (dir_ / "models/cereal_box_a/cereal_box_a.obj").string());
}

// The worlds in worlds/, checked against a stub catalogue holding every model of the real one, so
// their layout is validated even before models/ is generated.
class ShippedWorldTest : public WorldConfigTest {
 protected:
  static fs::path SourceDir() {
    const char* dir = std::getenv("COGREC_SOURCE_DIR");
    return dir != nullptr ? fs::path(dir) : fs::current_path();
  }
};

TEST_F(ShippedWorldTest, HomemateRoomsValidate) {
  WriteCatalogue(kAllModels);
  fs::create_directories(dir_ / "worlds");
  for (const std::string name : {"homemate_room.yaml", "homemate_room_dim.yaml"}) {
    const fs::path source = SourceDir() / "worlds" / name;
    ASSERT_TRUE(fs::exists(source)) << source;
    fs::copy_file(source, dir_ / "worlds" / name, fs::copy_options::overwrite_existing);
    const WorldConfig world = LoadWorldConfig((dir_ / "worlds" / name).string());
    EXPECT_EQ(world.objects.size(), 7u) << name;
    ASSERT_EQ(world.lights.size(), 1u) << name;
  }
}

TEST_F(ShippedWorldTest, RealHomemateRoomLoads) {
  const fs::path root = SourceDir();
  for (const char* needed : {"models/catalogue.yaml", "models/robot/homemate.urdf"}) {
    if (!fs::exists(root / needed)) {
      GTEST_SKIP() << (root / needed).string() << " does not exist yet (it is generated)";
    }
  }
  const WorldConfig world = LoadWorldConfig((root / "worlds/homemate_room.yaml").string());
  EXPECT_EQ(world.room.width_m, 2.2);
  EXPECT_EQ(world.room.length_m, 3.6);
  ASSERT_EQ(world.tables.size(), 1u);
  EXPECT_EQ(world.tables[0].center_m, (std::array<double, 2>{1.1, 1.8}));
  EXPECT_EQ(world.tables[0].size_m, (std::array<double, 3>{0.6, 0.6, 0.73}));

  std::vector<std::string> names;
  for (const auto& object : world.objects) names.push_back(object.name);
  EXPECT_EQ(names, (std::vector<std::string>{"yellow_cup", "cereal_box_a", "cereal_box_b",
                                             "green_bottle", "orange_jar", "red_can",
                                             "blue_box"}));
  const ObjectConfig& cup = world.objects[0];
  ASSERT_TRUE(cup.placement.fixed_xy_m.has_value());
  EXPECT_EQ(*cup.placement.fixed_xy_m, (std::array<double, 2>{1.1, 1.8}));

  // The robot starts in the corner, facing the table centre and looking down.
  EXPECT_EQ(world.robot.start_x_m, 0.4);
  EXPECT_EQ(world.robot.start_y_m, 0.4);
  EXPECT_NEAR(world.robot.start_yaw_rad, std::atan2(1.8 - 0.4, 1.1 - 0.4), 0.1 * kRadPerDeg);
  EXPECT_LT(world.robot.start_tilt_rad, 0.0);
  EXPECT_EQ(world.lights[0].intensity, 1.0);
  EXPECT_EQ(world.ambient, 0.15);
}

}  // namespace
}  // namespace cogrec::sim
