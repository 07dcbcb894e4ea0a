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
    // One draw a statement: the order in which a call's arguments are evaluated is the
    // compiler's (gcc and clang differ), a braced list's is left to right.
    const Eigen::Vector2d shift{uniform(-0.1, 0.1), uniform(-0.1, 0.1)};
    table.center_xy_W = centres[t] + shift;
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
    const double along_x = uniform(-0.35, 0.35), along_y = uniform(-0.35, 0.35);
    const Eigen::Vector2d local = {along_x * table.size_xy_m.x(), along_y * table.size_xy_m.y()};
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
      {1, "proposed", {"1268 5.000000 -25.000000 0.78994373975155252", "839 5.000000 -25.000000 0.73020903770127277", "521 -5.000000 -25.000000 0.61138286454900392", }},
      {2, "proposed", {"629 -5.000000 -10.000000 0.61628513534941731", "1069 -25.000000 -10.000000 0.53101511272457713", "3 -25.000000 -10.000000 0.49015718753688392", }},
      {3, "proposed", {"1077 5.000000 -25.000000 0.85743173116787075", "432 5.000000 -25.000000 0.73386525468030017", "1291 -5.000000 -25.000000 0.70978635454247552", }},
      {4, "proposed", {"798 5.000000 -10.000000 0.80884645711126435", "510 -5.000000 -10.000000 0.74203855417221654", "1404 -5.000000 -10.000000 0.71437667675182515", }},
      {5, "proposed", {"24 -15.000000 -10.000000 0.60823089513218576", "286 15.000000 -10.000000 0.40520057780787128", "3 -25.000000 -10.000000 0.48150771230377165", }},
      {6, "proposed", {"1232 -5.000000 -25.000000 0.76907499807376023", "1382 -5.000000 -25.000000 0.73577345743708644", "645 -5.000000 -25.000000 0.78286661637683541", }},
      {7, "proposed", {"692 15.000000 -10.000000 0.83499521895195683", "458 -5.000000 -10.000000 0.69143500780542311", "825 5.000000 -10.000000 0.65886654962829938", }},
      {8, "proposed", {"956 15.000000 -25.000000 0.61201954693728433", "664 25.000000 -10.000000 0.64707223629871535", "986 -25.000000 -10.000000 0.58432655026777502", }},
      {9, "proposed", {"1217 -5.000000 -25.000000 0.80829915769140903", "1170 -5.000000 -25.000000 0.73998785490098151", "286 -5.000000 -25.000000 0.72721799584172864", }},
      {10, "proposed", {"713 5.000000 -25.000000 0.69627976876135023", "1403 -5.000000 -10.000000 0.68248725808004229", "527 -15.000000 -25.000000 0.55709781497047883", }},
      {11, "proposed", {"33 5.000000 -10.000000 0.71991819625556741", "1076 -25.000000 -10.000000 0.55208118688970542", "720 -15.000000 -25.000000 0.60918520416331512", }},
      {12, "proposed", {"904 5.000000 -25.000000 0.76896646032715077", "661 -5.000000 -25.000000 0.6502937601080262", "997 -5.000000 -25.000000 0.71586823256824395", }},
      {1, "occlusion_blind", {"622 -5.000000 -25.000000 0.8463044737846438", "555 -5.000000 -25.000000 0.8329036747427172", "769 5.000000 -25.000000 0.85261143437777787", }},
      {2, "occlusion_blind", {"629 -5.000000 -10.000000 0.62391500541449429", "1069 -25.000000 -10.000000 0.61059714764125339", "2 -25.000000 -10.000000 0.58958151712387441", }},
      {3, "occlusion_blind", {"1200 -5.000000 -25.000000 0.89366218818777599", "938 -5.000000 -25.000000 0.88775736582998865", "904 -5.000000 -25.000000 0.88409409573078235", }},
      {4, "occlusion_blind", {"564 -5.000000 -10.000000 0.84975930515189313", "517 -5.000000 -10.000000 0.8302854285718948", "494 -5.000000 -10.000000 0.85000491743404294", }},
      {5, "occlusion_blind", {"23 -15.000000 -10.000000 0.65365650215137616", "269 15.000000 -10.000000 0.54245067293197624", "70 -25.000000 -10.000000 0.51186627967628717", }},
      {6, "occlusion_blind", {"536 -5.000000 -25.000000 0.89126192350731814", "747 -5.000000 -25.000000 0.88640029368312234", "677 -5.000000 -25.000000 0.88468212786861333", }},
      {7, "occlusion_blind", {"692 15.000000 -10.000000 0.862273462246402", "454 -15.000000 -10.000000 0.80733411359041429", "613 -5.000000 -10.000000 0.80325762640359277", }},
      {8, "occlusion_blind", {"956 15.000000 -25.000000 0.63037131195940599", "3 -25.000000 -10.000000 0.68756762072496258", "986 -25.000000 -10.000000 0.5963610607730655", }},
      {9, "occlusion_blind", {"1180 -5.000000 -25.000000 0.89095246146566509", "612 5.000000 -25.000000 0.88559783209365561", "1306 -5.000000 -25.000000 0.88334891456506781", }},
      {10, "occlusion_blind", {"527 -15.000000 -25.000000 0.82803412651827779", "775 5.000000 -25.000000 0.8120101752841884", "1403 -5.000000 -10.000000 0.82583944836816803", }},
      {11, "occlusion_blind", {"33 5.000000 -10.000000 0.75997675738794124", "25 -15.000000 -25.000000 0.71793264011770241", "128 -5.000000 -25.000000 0.70161458959873979", }},
      {12, "occlusion_blind", {"663 -5.000000 -25.000000 0.89079258073277445", "679 -5.000000 -25.000000 0.88483698139803291", "693 -5.000000 -25.000000 0.88284774263243593", }},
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
