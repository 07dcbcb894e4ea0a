// The proposed planner's choices on fixed scenes, held against the choices it made before its
// utility evaluation was made faster (issue 16: "without changing the chosen poses"). Each scene
// is a room with one to three tables and random boxes on them; the search looks from the corner,
// then plans and looks three times, each look synthesised from the boxes. The expected poses were
// recorded from the planner at commit d5632ac (before the speed-up), which evaluated every column
// for every head configuration; `COGREC_PRINT_PLANNER_GOLDEN=1` prints the lines again.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "search/object_search.h"
#include "search/utility.h"

namespace cogrec::search {
namespace {

struct Scene {
  SearchWorld world;
  std::vector<Box3d> boxes;
  TargetPrior target{"mug", {}};
};

// Scene `seed`: 1 to 3 tables of random size, height and yaw in the paper's room, 3 to 12 boxes.
Scene MakeScene(int seed) {
  std::mt19937 rng(static_cast<std::uint32_t>(seed));
  auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * (rng() / 4294967296.0); };
  Scene scene;
  const int tables = 1 + seed % 3;
  const Eigen::Vector2d centres[3] = {{1.1, 1.8}, {0.6, 2.9}, {1.6, 0.9}};
  for (int t = 0; t < tables; ++t) {
    TableLayout table;
    table.id = t;
    table.center_xy_W = centres[t] + Eigen::Vector2d(uniform(-0.1, 0.1), uniform(-0.1, 0.1));
    table.size_xy_m = {uniform(0.4, 0.7), uniform(0.4, 0.7)};
    table.yaw_rad = uniform(-0.3, 0.3);
    table.top_height_m = uniform(0.6, 0.8);
    scene.world.tables.push_back(table);
    scene.target.contexts.push_back({t, uniform(0.5, 1.5)});
  }
  const int count = 3 + static_cast<int>(uniform(0, 10));
  for (int i = 0; i < count; ++i) {
    const TableLayout& table = scene.world.tables[i % tables];
    Box3d b;
    b.size_m = {uniform(0.04, 0.12), uniform(0.04, 0.12), uniform(0.06, 0.3)};
    const Eigen::Vector2d local(uniform(-0.35, 0.35) * table.size_xy_m.x(),
                                uniform(-0.35, 0.35) * table.size_xy_m.y());
    const double c = std::cos(table.yaw_rad), s = std::sin(table.yaw_rad);
    b.center_W = {table.center_xy_W.x() + c * local.x() - s * local.y(),
                  table.center_xy_W.y() + s * local.x() + c * local.y(),
                  table.top_height_m + 0.5 * b.size_m.z()};
    b.yaw_rad = uniform(-0.8, 0.8);
    scene.boxes.push_back(b);
  }
  return scene;
}

// The planned poses of scene `seed`, one line each: standing cell, pan and tilt [deg], utility.
std::vector<std::string> PlannedPoses(int seed, const std::string& planner) {
  const Scene scene = MakeScene(seed);
  const CameraModel camera;
  SearchParams params;
  params.planner = planner;
  params.stop.max_poses = 100;
  params.stop.min_remaining_mass = 0.0;
  const BasePose2d start{0.3, 0.3, 0.0};
  ObjectSearch search(scene.world, scene.target, camera,
                      LoadDetectionModel("search/detection_model_provisional.yaml"), params, start);
  std::vector<std::string> lines;
  if (search.status() != PlanStatus::kPoseFound) return {search.message()};
  Action action;
  action.base = {start.x_m, start.y_m, std::atan2(1.5, 0.8)};
  AimAt(camera, action.base, scene.world.tables[0].AsBox().center_W, &action.pan_rad,
        &action.tilt_rad);
  for (int step = 0; step < 4; ++step) {
    const RigidTransform X_WC = CameraPoseInWorld(camera, action.base, action.pan_rad,
                                                  action.tilt_rad);
    search.Update(action, SynthesizeObservation(scene.world, scene.boxes, camera, X_WC));
    if (step == 3) break;
    const PlanResult plan = search.PlanNextPose();
    if (plan.status != PlanStatus::kPoseFound) {
      lines.push_back(ToString(plan.status));
      break;
    }
    char line[160];
    std::snprintf(line, sizeof line, "%d %.6f %.6f %.17g", plan.action.standing,
                  plan.action.pan_rad * 180 / M_PI, plan.action.tilt_rad * 180 / M_PI,
                  plan.utility);
    lines.push_back(line);
    action = plan.action;
  }
  return lines;
}

struct Golden {
  int seed;
  const char* planner;
  std::vector<std::string> lines;
};

// Recorded at d5632ac (see the file comment).
const std::vector<Golden>& Recorded() {
  static const std::vector<Golden> recorded = {
      {1, "proposed", {"563 -5.000000 -25.000000 0.67203189649183881", "1346 -35.000000 -25.000000 0.61567960270309152", "704 15.000000 -25.000000 0.54129955805233065", }},
      {2, "proposed", {"33 5.000000 -10.000000 0.69146579349303572", "22 -15.000000 -25.000000 0.51075516011806388", "378 25.000000 -10.000000 0.41593713352742212", }},
      {3, "proposed", {"1250 5.000000 -25.000000 0.86661205888949133", "888 5.000000 -25.000000 0.71668720577693779", "1002 5.000000 -25.000000 0.68413514386256991", }},
      {4, "proposed", {"774 5.000000 -10.000000 0.8187860473305093", "544 -5.000000 -10.000000 0.76752704957178364", "1393 -5.000000 -10.000000 0.69178832390661871", }},
      {5, "proposed", {"24 -15.000000 -10.000000 0.62417869618428412", "966 -35.000000 -10.000000 0.44431805473028835", "504 -15.000000 -10.000000 0.6602760195325873", }},
      {6, "proposed", {"1130 -5.000000 -25.000000 0.78428428207479362", "1098 -5.000000 -25.000000 0.8113140510827096", "816 5.000000 -25.000000 0.73682846982921368", }},
      {7, "proposed", {"664 15.000000 -10.000000 0.84570270567761208", "1320 -5.000000 -10.000000 0.73295610402331968", "340 -5.000000 -10.000000 0.70293257953535715", }},
      {8, "proposed", {"780 15.000000 -10.000000 0.53559878871385158", "991 -35.000000 -25.000000 0.66514505571664273", "1 -25.000000 -10.000000 0.59757279763634807", }},
      {9, "proposed", {"1262 -5.000000 -25.000000 0.8168870485016051", "292 -5.000000 -25.000000 0.74176947448068675", "859 5.000000 -25.000000 0.67171458376228743", }},
      {10, "proposed", {"776 5.000000 -25.000000 0.70868131667509904", "1443 -5.000000 -10.000000 0.66977454205925591", "560 -5.000000 -25.000000 0.44975025374828465", }},
      {11, "proposed", {"33 -5.000000 -25.000000 0.65499423059270878", "453 5.000000 -25.000000 0.4592568256086309", "812 -15.000000 -10.000000 0.57104206207980657", }},
      {12, "proposed", {"1056 -5.000000 -25.000000 0.80053050336431741", "1133 5.000000 -25.000000 0.65135201977541246", "228 -5.000000 -25.000000 0.6370291036423148", }},
      {1, "occlusion_blind", {"521 -5.000000 -25.000000 0.78298614216466045", "493 -5.000000 -25.000000 0.77339714613475519", "589 -5.000000 -25.000000 0.77782221347425762", }},
      {2, "occlusion_blind", {"33 5.000000 -10.000000 0.74818778487922699", "33 5.000000 -25.000000 0.67122566654505822", "344 15.000000 -10.000000 0.65915883460761937", }},
      {3, "occlusion_blind", {"688 -5.000000 -25.000000 0.891835615216648", "702 -5.000000 -25.000000 0.88645618788122893", "902 5.000000 -25.000000 0.88429198743971449", }},
      {4, "occlusion_blind", {"563 -5.000000 -10.000000 0.8580695596752268", "821 5.000000 -10.000000 0.84559873637989424", "491 -5.000000 -10.000000 0.84848892313222046", }},
      {5, "occlusion_blind", {"22 -15.000000 -10.000000 0.64758204568030031", "287 15.000000 -10.000000 0.48882902843826892", "663 25.000000 -10.000000 0.59848889167756147", }},
      {6, "occlusion_blind", {"1203 -5.000000 -25.000000 0.89142343575262883", "1015 -5.000000 -25.000000 0.8865820239717993", "1072 -5.000000 -25.000000 0.88482875997790822", }},
      {7, "occlusion_blind", {"641 15.000000 -10.000000 0.86942163115678839", "423 -5.000000 -10.000000 0.81807578267541714", "672 -5.000000 -10.000000 0.81842882431681818", }},
      {8, "occlusion_blind", {"781 15.000000 -10.000000 0.54197372933179799", "991 -35.000000 -25.000000 0.67508142704741647", "1 -25.000000 -10.000000 0.65257332043990102", }},
      {9, "occlusion_blind", {"1079 -5.000000 -25.000000 0.89267591672056479", "513 -5.000000 -25.000000 0.88500342029732593", "547 5.000000 -25.000000 0.88317952788643295", }},
      {10, "occlusion_blind", {"593 -15.000000 -25.000000 0.83200005808662136", "656 -5.000000 -25.000000 0.81528676526077337", "622 -15.000000 -25.000000 0.80955390756951284", }},
      {11, "occlusion_blind", {"32 -5.000000 -25.000000 0.71757744236992771", "33 5.000000 -10.000000 0.67156802871798749", "117 -5.000000 -25.000000 0.68396058025185025", }},
      {12, "occlusion_blind", {"1217 -5.000000 -25.000000 0.8917914403623225", "1174 5.000000 -25.000000 0.88473842179348816", "1140 5.000000 -25.000000 0.88203941923080686", }},
  };
  return recorded;
}

TEST(PlannerRegressionTest, ChoosesThePosesItChoseBeforeTheSpeedUp) {
  const bool print = std::getenv("COGREC_PRINT_PLANNER_GOLDEN") != nullptr;
  if (print) {
    for (const char* planner : {"proposed", "occlusion_blind"}) {
      for (int seed = 1; seed <= 12; ++seed) {
        std::printf("      {%d, \"%s\", {", seed, planner);
        for (const std::string& line : PlannedPoses(seed, planner)) {
          std::printf("\"%s\", ", line.c_str());
        }
        std::printf("}},\n");
      }
    }
    GTEST_SKIP() << "printed the golden lines";
  }
  ASSERT_FALSE(Recorded().empty());
  for (const Golden& golden : Recorded()) {
    EXPECT_EQ(PlannedPoses(golden.seed, golden.planner), golden.lines)
        << "scene " << golden.seed << ", planner " << golden.planner;
  }
}

}  // namespace
}  // namespace cogrec::search
