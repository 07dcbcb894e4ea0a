// Bad input through the CLI (issue 15): one row per kind of bad input across worlds, scenarios,
// study files, models, catalogues, URDFs, meshes, PCDs, frame directories and flags. Each must end
// with exactly one line on stderr that names the file, key or flag and the problem, the row's exit
// status, no crash, and no output left behind.
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/app/run_cogrec.h"

namespace cogrec {
namespace {

namespace fs = std::filesystem;
using testing::RunCogrec;

std::string Read(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

void Write(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path, std::ios::binary) << text;
}

// `text` with its first `from` replaced by `to`; the test fails when `from` is absent, so that a
// row never silently tests the good file.
std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << "'" << from << "' is not in the file any more";
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

struct Row {
  std::string name;
  std::string args;     // cogrec's arguments
  std::string pattern;  // regex the one stderr line must match
  int status = 1;
};

class BadInputTable : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("cogrec_bad_input_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const fs::path source(COGREC_SOURCE_DIR);
    // The good world with absolute paths, so that variants can live in the temp folder.
    world_ = Read(source / "worlds/homemate_room.yaml");
    world_ = Replace(world_, "../models/catalogue.yaml", (source / "models/catalogue.yaml").string());
    world_ = Replace(world_, "../models/robot/homemate.urdf",
                     (source / "models/robot/homemate.urdf").string());
    catalogue_ = Read(source / "models/catalogue.yaml");
    std::string absolute_meshes = catalogue_;
    for (std::size_t at; (at = absolute_meshes.find("mesh: ")) != std::string::npos;) {
      absolute_meshes.replace(at, 6, "mesh@ " + (source / "models").string() + "/");
    }
    for (std::size_t at; (at = absolute_meshes.find("mesh@ ")) != std::string::npos;) {
      absolute_meshes.replace(at, 6, "mesh: ");
    }
    catalogue_ = absolute_meshes;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  // A world variant and its path.
  static std::string World(const std::string& name, const std::string& text) {
    const fs::path path = dir_ / (name + ".yaml");
    Write(path, text);
    return path.string();
  }
  static std::string File(const std::string& name, const std::string& text) {
    const fs::path path = dir_ / name;
    Write(path, text);
    return path.string();
  }
  static std::string Out(const std::string& name) { return (dir_ / "out" / name).string(); }

  static fs::path dir_;
  static std::string world_, catalogue_;
};

fs::path BadInputTable::dir_;
std::string BadInputTable::world_, BadInputTable::catalogue_;

std::string Pcd(const std::string& fields, const std::string& sizes, const std::string& types,
                int width, int height, const std::string& data, const std::string& body) {
  std::ostringstream text;
  text << "# .PCD v0.7\nVERSION 0.7\nFIELDS " << fields << "\nSIZE " << sizes << "\nTYPE "
       << types << "\nCOUNT 1 1 1 1\nWIDTH " << width << "\nHEIGHT " << height
       << "\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << width * height << "\nDATA " << data << "\n"
       << body;
  return text.str();
}

TEST_F(BadInputTable, EveryRowIsOneLineNamingTheProblemAndANonZeroExit) {
  const std::string w = world_;
  const std::string source = COGREC_SOURCE_DIR;
  const std::string models = source + "/../build-does-not-exist/models.json";
  auto render = [&](const std::string& world) { return "render " + world + " --out " + Out("r"); };
  std::vector<Row> rows = {
      // Worlds.
      {"world missing", render(dir_ / "nope.yaml"), "nope.yaml.*(no such|cannot|not found)"},
      {"world empty", render(World("empty", "")), "empty.yaml"},
      {"world binary", render(World("binary", std::string("\x01\x02\xff\xfe\x00\x7f", 6))),
       "binary.yaml"},
      {"world not YAML", render(World("unbalanced", "tables: [ {name: t")), "unbalanced.yaml"},
      {"world unknown key", render(World("unknown_key", w + "colour: red\n")),
       "unknown_key.yaml.*colour"},
      {"world negative size", render(World("neg", Replace(w, "size_m: [0.6, 0.6, 0.73]",
                                                          "size_m: [0.6, -0.6, 0.73]"))),
       "neg.yaml: tables\\[0\\].size_m"},
      {"world NaN", render(World("nan", Replace(w, "size_m: [0.6, 0.6, 0.73]",
                                                "size_m: [.nan, 0.6, 0.73]"))),
       "nan.yaml: tables\\[0\\].size_m"},
      {"world infinite", render(World("inf", Replace(w, "intensity: 1.0", "intensity: .inf"))),
       "inf.yaml: lights\\[0\\].intensity"},
      {"world wrong type", render(World("type", Replace(w, "ambient: 0.15", "ambient: bright"))),
       "type.yaml: ambient"},
      {"world duplicate object", render(World("dup", Replace(w, "  - model: orange_jar",
                                                             "  - model: green_bottle"))),
       "dup.yaml: objects\\[4\\].name.*already used"},
      {"world unknown model", render(World("model", Replace(w, "model: red_can", "model: sofa"))),
       "model.yaml: objects\\[5\\].model.*sofa"},
      {"world unknown table", render(World("table", Replace(w, "    table: table\n    xy_m: [1.1, 1.8]",
                                                            "    table: desk\n    xy_m: [1.1, 1.8]"))),
       "table.yaml: objects\\[0\\].table.*desk"},
      {"world off the table", render(World("off", Replace(w, "xy_m: [1.1, 1.8]", "xy_m: [2.0, 3.0]"))),
       "off.yaml: objects\\[0\\].xy_m"},
      {"world negative seed", render(World("seed", Replace(w, "seed: 7", "seed: -3"))),
       "seed.yaml: seed"},
      {"world light outside", render(World("light", Replace(w, "position_m: [1.1, 1.8, 2.3]",
                                                            "position_m: [9, 1.8, 2.3]"))),
       "light.yaml: lights\\[0\\].position_m"},
      {"world kinect unknown key", render(World("kinect", Replace(w, "kinect: {ideal: false}",
                                                                  "kinect: {ideal: false, fps: 60}"))),
       "kinect.yaml: kinect.*fps"},
      {"world URDF missing", render(World("urdf", Replace(w, "homemate.urdf", "gone.urdf"))),
       "urdf.yaml: robot.urdf.*gone.urdf"},
      {"world catalogue missing", render(World("cat", Replace(w, "catalogue.yaml", "gone.yaml"))),
       "cat.yaml: catalogue"},
      // Catalogues.
      {"catalogue unknown key",
       render(World("cat_key", Replace(w, source + "/models/catalogue.yaml",
                                       File("catalogue_cat_key.yaml", Replace(catalogue_, "    mass_kg: 0.15",
                                                                    "    mass_kg: 0.15\n    price: 3"))))),
       "catalogue_cat_key.yaml: objects.yellow_cup.*price"},
      {"catalogue bad role",
       render(World("cat_role", Replace(w, source + "/models/catalogue.yaml",
                                        File("catalogue_cat_role.yaml", Replace(catalogue_, "role: target",
                                                                      "role: decoration"))))),
       "catalogue_cat_role.yaml: objects.yellow_cup.role"},
      {"catalogue mesh missing",
       render(World("cat_mesh", Replace(w, source + "/models/catalogue.yaml",
                                        File("catalogue_cat_mesh.yaml", Replace(catalogue_, "yellow_cup/yellow_cup.obj",
                                                                      "yellow_cup/gone.obj"))))),
       "catalogue_cat_mesh.yaml: objects.yellow_cup.mesh"},
      // Meshes.
      {"mesh with no faces",
       render(World("mesh_nofaces", Replace(w, source + "/models/catalogue.yaml",
                                            File("cat_nofaces.yaml",
                                                 Replace(catalogue_, source + "/models/yellow_cup/yellow_cup.obj",
                                                         File("nofaces.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n")))))),
       "nofaces.obj"},
      {"mesh garbage",
       render(World("mesh_garbage", Replace(w, source + "/models/catalogue.yaml",
                                            File("cat_garbage.yaml",
                                                 Replace(catalogue_, source + "/models/yellow_cup/yellow_cup.obj",
                                                         File("garbage.obj", std::string(200, '\x07'))))))),
       "garbage.obj"},
      // URDFs.
      {"URDF not XML", render(World("urdf_xml", Replace(w, source + "/models/robot/homemate.urdf",
                                                        File("bad.urdf", "<robot name='x'><link")))),
       "bad.urdf"},
      {"URDF without the camera link",
       render(World("urdf_nocam", Replace(w, source + "/models/robot/homemate.urdf",
                                          File("nocam.urdf", "<robot name='r'><link name='base_link'/></robot>")))),
       "nocam.urdf.*(camera|link|joint)"},
      // Scenarios.
      {"scenario missing target", "run " + File("s1.yaml", "world: " + source +
                                                   "/worlds/homemate_room.yaml\n") + " --out " + Out("s1"),
       "s1.yaml: target"},
      {"scenario unknown planner",
       "run " + File("s2.yaml", "world: " + source + "/worlds/homemate_room.yaml\ntarget: yellow_cup\n"
                                "search: {planner: psychic}\n") + " --out " + Out("s2"),
       "s2.yaml: search.planner.*psychic"},
      {"scenario unknown target",
       "run " + File("s3.yaml", "world: " + source + "/worlds/homemate_room.yaml\ntarget: unicorn\n") +
           " --out " + Out("s3"),
       "s3.yaml: target.*unicorn"},
      {"scenario zero budget",
       "run " + File("s4.yaml", "world: " + source + "/worlds/homemate_room.yaml\ntarget: yellow_cup\n"
                                "search: {stop: {max_poses: 0}}\n") + " --out " + Out("s4"),
       "s4.yaml: search.stop.max_poses"},
      {"scenario world missing",
       "run " + File("s5.yaml", "world: nowhere.yaml\ntarget: yellow_cup\n") + " --out " + Out("s5"),
       "s5.yaml: world"},
      // Study files.
      {"study zero trials",
       "study " + File("st1.yaml", "trials: 0\ntargets: [yellow_cup]\nplanners: [proposed]\n"
                                   "worlds: {base: " + source + "/worlds/homemate_room.yaml}\n") +
           " --out " + Out("st1"),
       "st1.yaml: trials"},
      {"study unknown planner",
       "study " + File("st2.yaml", "targets: [yellow_cup]\nplanners: [proposed, greedy]\n"
                                   "worlds: {base: " + source + "/worlds/homemate_room.yaml}\n") +
           " --out " + Out("st2"),
       "st2.yaml: planners.*greedy"},
      {"study duplicate target",
       "study " + File("st3.yaml", "targets: [red_can, red_can]\nplanners: [proposed]\n"
                                   "worlds: {base: " + source + "/worlds/homemate_room.yaml}\n") +
           " --out " + Out("st3"),
       "st3.yaml: targets.*twice"},
      {"study unknown clutter placement",
       "study " + File("st4.yaml", "targets: [yellow_cup]\nplanners: [proposed]\n"
                                   "worlds: {base: " + source + "/worlds/homemate_room.yaml,"
                                   " clutter: {placement: [piled]}}\n") + " --out " + Out("st4"),
       "st4.yaml: worlds.clutter.placement: unknown placement 'piled'"},
      {"study unknown key",
       "study " + File("st5.yaml", "targets: [yellow_cup]\nplanners: [proposed]\nrepeats: 3\n"
                                   "worlds: {base: " + source + "/worlds/homemate_room.yaml}\n") +
           " --out " + Out("st5"),
       "st5.yaml.*repeats"},
      {"study unknown mode",
       "study " + File("st9.yaml", "targets: [yellow_cup]\nplanners: [proposed]\nmode: dry_run\n"
                                   "worlds: {base: " + source + "/worlds/homemate_room.yaml}\n") +
           " --out " + Out("st9"),
       "st9.yaml: mode: 'dry_run' is not a mode \\(valid: full, planning_only\\)"},
      {"study occluder as target",
       "study " + File("st6.yaml", "targets: [cereal_box_a]\nplanners: [proposed]\n"
                                   "worlds: {base: " + source + "/worlds/homemate_room.yaml}\n") +
           " --out " + Out("st6"),
       "st6.yaml.*cereal_box_a"},
      // Models.
      {"models not JSON", "run scenarios/cup_in_plain_view.yaml --models " +
                              File("m1.json", "this is not json") + " --out " + Out("m1"),
       "m1.json"},
      {"models empty", "run scenarios/cup_in_plain_view.yaml --models " + File("m2.json", "") +
                           " --out " + Out("m2"),
       "m2.json"},
      {"models truncated", "run scenarios/cup_in_plain_view.yaml --models " +
                               File("m3.json", "{\"objects\": [{\"name\": \"yellow_cup\",") +
                               " --out " + Out("m3"),
       "m3.json"},
      {"models missing", "run scenarios/cup_in_plain_view.yaml --models " + models + " --out " +
                             Out("m4"),
       "models.json: no such file"},
      // PCDs.
      {"PCD empty", "recognize --cloud " + File("p1.pcd", "") + " --out " + Out("p1"), "p1.pcd"},
      {"PCD binary", "recognize --cloud " + File("p2.pcd", std::string(4096, '\x03')) + " --out " +
                         Out("p2"),
       "p2.pcd"},
      {"PCD truncated",
       "recognize --cloud " + File("p3.pcd", Pcd("x y z rgb", "4 4 4 4", "F F F U", 640, 480,
                                                  "binary", std::string(1600, '\0'))) +
           " --out " + Out("p3"),
       "p3.pcd"},
      {"PCD not organized",
       "recognize --cloud " + File("p4.pcd", Pcd("x y z rgb", "4 4 4 4", "F F F U", 4, 1, "ascii",
                                                  "0 0 1 0\n0 0 1 0\n0 0 1 0\n0 0 1 0\n")) +
           " --out " + Out("p4"),
       "p4.pcd: not organized"},
      {"PCD lying header",
       "recognize --cloud " + File("p5.pcd", Pcd("x y z rgb", "1 1 1 1", "F F F U", 640, 480,
                                                  "binary", std::string(640 * 480 * 4, '\0'))) +
           " --out " + Out("p5"),
       "p5.pcd"},
      {"PCD wrong size",
       "recognize --cloud " + File("p6.pcd", Pcd("x y z rgb", "4 4 4 4", "F F F U", 2, 2, "ascii",
                                                  "0 0 1 0\n0 0 1 0\n0 0 1 0\n0 0 1 0\n")) +
           " --out " + Out("p6"),
       "p6.pcd: is 2 x 2"},
      {"PCD without colour",
       "recognize --cloud " + File("p7.pcd", Pcd("x y z i", "4 4 4 4", "F F F F", 640, 480,
                                                  "binary", std::string(640 * 480 * 16, '\0'))) +
           " --out " + Out("p7"),
       "p7.pcd: has no rgb"},
      {"PCD missing", "recognize --cloud " + (dir_ / "gone.pcd").string() + " --out " + Out("p8"),
       "gone.pcd: no such file"},
      // sensor-stats.
      {"sensor-stats path missing", "sensor-stats real=" + (dir_ / "no_captures").string(),
       "no_captures: no such file or folder"},
      {"sensor-stats folder without captures",
       "sensor-stats real=" +
           (fs::create_directories(dir_ / "no_pcds"), (dir_ / "no_pcds").string()),
       "no_pcds: the folder holds no .pcd file or frame directory"},
      {"sensor-stats PCD not organized", "sensor-stats real=" + (dir_ / "p4.pcd").string(),
       "p4.pcd: not organized"},
      {"sensor-stats empty name", "sensor-stats =" + (dir_ / "p4.pcd").string(),
       "expected NAME=PATH"},
      {"sensor-stats window too small", "sensor-stats --window 2 --rendered 1",
       "--window: must be"},
      {"sensor-stats negative views", "sensor-stats --rendered -3",
       "^cogrec: --rendered: must be at least 0, got -3"},
      {"sensor-stats nothing to measure", "sensor-stats", "NAME=PATH or --rendered"},
      {"sensor-stats json folder missing",
       "sensor-stats --rendered 1 --json " + (dir_ / "no_dir" / "s.json").string(),
       "s.json: --json: folder"},
      // Frame directories.
      {"frame directory missing",
       "recognize --frame " + (dir_ / "no_frame").string() + " --out " + Out("f1"), "no_frame"},
      {"frame directory empty",
       "recognize --frame " + (fs::create_directories(dir_ / "empty_frame"), (dir_ / "empty_frame").string()) +
           " --out " + Out("f2"),
       "empty_frame"},
      {"frame depth garbage",
       "recognize --frame " + (File("bad_frame/depth.png", "not a png"), (dir_ / "bad_frame").string()) +
           " --out " + Out("f3"),
       "bad_frame"},
      // Flags.
      {"unknown flag", "render worlds/homemate_room.yaml --colour red --out " + Out("fl1"),
       "--colour", 2},
      {"seed not a number", "render worlds/homemate_room.yaml --seed abc --out " + Out("fl2"),
       "--seed", 2},
      {"unknown GL context", "render worlds/homemate_room.yaml --context vulkan --out " + Out("fl3"),
       "--context.*vulkan"},
      {"robot pose of two numbers", "render worlds/homemate_room.yaml --robot 1,2 --out " + Out("fl4"),
       "--robot"},
      {"tilt outside the joint limits", "render worlds/homemate_room.yaml --tilt 200 --out " + Out("fl5"),
       "tilt"},
      {"output through a file", "render worlds/homemate_room.yaml --out " +
                                    File("a_file", "x") + "/out",
       "a_file is a file"},
      {"study jobs not a number", "study tests/study/data/tiny_study.yaml --jobs many --out " +
                                      Out("fl6"),
       "--jobs", 2},
      {"study shard 0/0", "study tests/study/data/tiny_study.yaml --shard 0/0 --out " + Out("fl7"),
       "--shard"},
      {"unknown planner flag", "run scenarios/paper_case_study.yaml --planner psychic --out " +
                                   Out("fl8"),
       "--planner.*psychic", 2},
      {"no subcommand", "", "subcommand", 2},
      // Flags that set a params field: the error names the flag, never the field.
      {"calibrate distance bins not increasing",
       "calibrate --models " + models + " --distances 1.2,0.9 --out " + Out("fl9"),
       "^cogrec: --distances: must be strictly increasing positive metres, got"},
      {"calibrate light bin above 1",
       "calibrate --models " + models + " --lights 0.5,2 --out " + Out("fl10"),
       "^cogrec: --lights: must be strictly increasing numbers in \\(0, 1\\]"},
      {"calibrate angle bin above 90",
       "calibrate --models " + models + " --angles 10,95 --out " + Out("fl11"),
       "^cogrec: --angles: must be strictly increasing degrees"},
      {"calibrate min-posterior above 1",
       "calibrate --models " + models + " --min-posterior 1.5 --out " + Out("fl12"),
       "^cogrec: --min-posterior: must be in \\[0, 1\\], got 1.5"},
      {"evaluate-segmentation rendered views negative",
       "evaluate-segmentation --rendered -2", "^cogrec: --rendered: must be at least 0, got -2"},
      {"evaluate-segmentation recognizer setting without models",
       "evaluate-segmentation --rendered 1 --set split_min_part_evidence=-3",
       "^cogrec: --set split_min_part_evidence=-3: split_min_part_evidence is the recognizer's, "
       "which runs with --models only"},
      {"evaluate-segmentation switch set to 2",
       "evaluate-segmentation --rendered 1 --models " + models + " --set split_touching_objects=2",
       "^cogrec: --set split_touching_objects=2: give 0 or 1"},
      {"evaluate-segmentation setting unknown",
       "evaluate-segmentation --rendered 1 --set colour=1",
       "^cogrec: --set colour=1: expected NAME=VALUE with NAME one of contexts\\."},
  };
  ASSERT_GE(rows.size(), 40u);
  for (const Row& row : rows) {
    SCOPED_TRACE(row.name + ": cogrec " + row.args);
    const auto run = RunCogrec(row.args);
    EXPECT_EQ(run.status, row.status) << run.stderr_text;
    // One line, naming what is wrong.
    EXPECT_EQ(std::count(run.stderr_text.begin(), run.stderr_text.end(), '\n'), 1)
        << run.stderr_text;
    EXPECT_TRUE(std::regex_search(run.stderr_text, std::regex(row.pattern))) << run.stderr_text;
    EXPECT_EQ(run.stderr_text.find("internal error"), std::string::npos) << run.stderr_text;
    // Not a params struct's field ("CalibrationParams.distance_bins_m") in the user's face.
    EXPECT_FALSE(std::regex_search(run.stderr_text, std::regex("[A-Za-z]+Params\\.")))
        << run.stderr_text;
  }
  // Nothing left behind as if it were a result.
  EXPECT_FALSE(fs::exists(dir_ / "out")) << "an output directory was written for bad input";
}

}  // namespace
}  // namespace cogrec
