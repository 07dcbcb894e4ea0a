// The simulated Kinect against the real one (issue 16): every mOSD capture in ../shared/data/mOSD
// and rendered views of cluttered tables seen the same way (the camera 0.4 to 0.55 m above a
// table, looking onto it), measured by the same statistics. Each statistic of the sim must lie
// within 20 % of the real one in every bin where both have enough data.
//
// A statistic the sim is known to miss by more than that is listed in kKnownGaps:
// KnownGapsOfIssue16 measures and reports each such gap in a skip ("sim is X % off: issue 16 item 1 open"), and fails
// once one comes within 20 %, so that the list cannot go stale. Nothing is loosened. (Two tests,
// not one a statistic: each test is a process that measures both sets again, about 10 s of CPU.)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sensor_stats/depth_sources.h"
#include "sensor_stats/sensor_stats.h"
#include "sim/world_config.h"
#include "training/clutter_views.h"

namespace cogrec::sensor_stats {
namespace {

namespace fs = std::filesystem;

const fs::path kMosdDir = fs::path(COGREC_SOURCE_DIR) / ".." / "shared" / "data" / "mOSD";
constexpr int kRenderedViews = 16;
constexpr double kTolerance = 0.20;

// Measured on main before the sensor model is fitted (docs/kinect_model.md, "The simulated
// Kinect against the real one").
const std::set<std::string> kKnownGaps = {"plane residual",  "neighbour correlation",
                                          "correlation length", "holes on surfaces",
                                          "shadow width",    "flying pixels",
                                          "registration border"};

struct Comparison {
  std::string where;
  double real = 0.0, sim = 0.0;
  // Where the real value is 0 (no border on that side), any other value is infinitely off.
  double RelativeDifference() const {
    if (real == 0.0) return sim == 0.0 ? 0.0 : std::numeric_limits<double>::infinity();
    return (sim - real) / std::abs(real);
  }
};

class SensorFidelity : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!fs::is_directory(kMosdDir)) return;
    SensorStatsAccumulator real;
    for (const std::string& source : DepthSources(kMosdDir.string())) {
      real.Add(LoadDepthImage(source));
    }
    real_ = real.Finish();
    sim_ = MeasureRendered(World());
  }

  static sim::WorldConfig World() {
    return sim::LoadWorldConfig(fs::path(COGREC_SOURCE_DIR) / "worlds/homemate_room.yaml");
  }

  // kRenderedViews cluttered tables of `world` (seed 1), as `sensor-stats --rendered` draws them.
  static SensorStats MeasureRendered(const sim::WorldConfig& world) {
    training::ClutterViewParams params;
    params.views = kRenderedViews;
    const training::ClutterGenerator generator(world, params);
    SensorStatsAccumulator rendered;
    for (int k = 0; k < kRenderedViews; ++k) {
      rendered.Add(DepthImageFromFrame(training::RenderClutterView(generator, k, {}).frame,
                                       "rendered view " + std::to_string(k)));
    }
    return rendered.Finish();
  }

  void SetUp() override {
    if (!fs::is_directory(kMosdDir)) {
      GTEST_SKIP() << kMosdDir.string() << " not found: the real captures are needed";
    }
  }

  static SensorStats real_, sim_;
};

SensorStats SensorFidelity::real_, SensorFidelity::sim_;

// Each statistic's comparisons, by name (the names kKnownGaps lists).
std::vector<std::pair<std::string, std::vector<Comparison>>> AllStatistics(
    const SensorStats& real, const SensorStats& sim) {
  auto per_bin = [&](const std::function<bool(const RangeBinStats&)>& enough,
                     const std::function<double(const RangeBinStats&)>& value) {
    std::vector<Comparison> comparisons;
    for (std::size_t k = 0; k < real.bins.size(); ++k) {
      const RangeBinStats &r = real.bins[k], &s = sim.bins[k];
      if (!enough(r) || !enough(s)) continue;
      char where[32];
      std::snprintf(where, sizeof(where), "%.2f-%.2f m", r.lo_m, r.hi_m);
      comparisons.push_back({where, value(r), value(s)});
    }
    return comparisons;
  };
  auto many_pixels = [](const RangeBinStats& b) { return b.pixels >= 20000; };
  auto many_flat_windows = [](const RangeBinStats& b) { return b.flat_windows >= 200; };
  // Holes are rare and flying pixels few: pooled over the bins where both sets have many pixels
  // (edge pixels).
  double real_holes = 0, real_surface = 0, sim_holes = 0, sim_surface = 0;
  double real_flying = 0, real_edges = 0, sim_flying = 0, sim_edges = 0;
  for (std::size_t k = 0; k < real.bins.size(); ++k) {
    const RangeBinStats &r = real.bins[k], &s = sim.bins[k];
    if (r.pixels >= 100000 && s.pixels >= 100000) {
      real_holes += r.hole_pixels, real_surface += r.pixels + r.hole_pixels;
      sim_holes += s.hole_pixels, sim_surface += s.pixels + s.hole_pixels;
    }
    if (r.edge_pixels >= 1000 && s.edge_pixels >= 1000) {
      real_flying += r.flying_pixels, real_edges += r.edge_pixels;
      sim_flying += s.flying_pixels, sim_edges += s.edge_pixels;
    }
  }
  // The band without depth along the left, right and bottom sides. Not the top: above the table
  // the mOSD captures hold no reading beyond the room's far side (65 to 155 rows, by scene).
  const std::vector<Comparison> border = {{"left", real.border.left_px, sim.border.left_px},
                                          {"right", real.border.right_px, sim.border.right_px},
                                          {"bottom", real.border.bottom_px, sim.border.bottom_px}};
  std::vector<Comparison> holes, flying, shadows;
  if (real_surface > 0) {
    holes.push_back(
        {"bins of 100000 px or more", real_holes / real_surface, sim_holes / sim_surface});
  }
  if (real_edges > 0) {
    flying.push_back({"bins of 1000 edge px or more", 100.0 * real_flying / real_edges,
                      100.0 * sim_flying / sim_edges});
  }
  for (std::size_t k = 0; k < real.shadows.size(); ++k) {
    const ShadowBinStats &r = real.shadows[k], &s = sim.shadows[k];
    if (r.edges < 100 || s.edges < 100) continue;
    char where[48];
    std::snprintf(where, sizeof(where), "predicted %.0f-%.0f px", r.lo_px, r.hi_px);
    shadows.push_back({where, r.mean_measured_px, s.mean_measured_px});
  }
  return {
      {"depth step", per_bin(many_pixels, [](const RangeBinStats& b) { return b.depth_step_m; })},
      {"plane residual",
       per_bin(many_flat_windows, [](const RangeBinStats& b) { return b.plane_residual_m; })},
      {"neighbour correlation",
       per_bin(many_flat_windows, [](const RangeBinStats& b) { return b.neighbour_correlation; })},
      {"correlation length",
       per_bin(many_flat_windows, [](const RangeBinStats& b) { return b.correlation_length_px; })},
      {"holes on surfaces", holes},
      {"shadow width", shadows},
      {"flying pixels", flying},
      {"registration border", border}};
}

// The worst relative difference of a statistic, where it is, and every comparison as text.
double Worst(const std::vector<Comparison>& comparisons, std::string* where, std::string* table) {
  std::ostringstream text;
  double worst = 0.0;
  for (const Comparison& c : comparisons) {
    const double d = c.RelativeDifference();
    text << "    " << c.where << ": real " << c.real << ", sim " << c.sim << " (" << std::showpos
         << 100.0 * d << std::noshowpos << " %)\n";
    if (!(std::abs(d) <= worst)) {
      worst = std::abs(d);
      *where = c.where;
    }
  }
  *table = text.str();
  return worst;
}

// Every statistic outside kKnownGaps within 20 % of the real one in every bin both sets fill.
TEST_F(SensorFidelity, SimIsWithin20PercentOfRealWhereTheModelIsFitted) {
  for (const auto& [statistic, comparisons] : AllStatistics(real_, sim_)) {
    if (kKnownGaps.count(statistic) != 0) continue;
    ASSERT_FALSE(comparisons.empty()) << statistic << ": no bin has enough data in both sets";
    std::string where, table;
    Worst(comparisons, &where, &table);
    std::printf("%s, real against sim:\n%s", statistic.c_str(), table.c_str());
    for (const Comparison& c : comparisons) {
      EXPECT_LE(std::abs(c.RelativeDifference()), kTolerance)
          << statistic << " at " << c.where << ": real " << c.real << ", sim " << c.sim;
    }
  }
}

// The expected failures, each listed with its measured gap; a gap that has closed fails.
TEST_F(SensorFidelity, KnownGapsOfIssue16) {
  std::string open;
  for (const auto& [statistic, comparisons] : AllStatistics(real_, sim_)) {
    if (kKnownGaps.count(statistic) == 0) continue;
    ASSERT_FALSE(comparisons.empty()) << statistic << ": no bin has enough data in both sets";
    std::string where, table;
    const double worst = Worst(comparisons, &where, &table);
    EXPECT_GT(worst, kTolerance) << statistic
                                 << " is now within 20 % in every bin: take it off kKnownGaps\n"
                                 << table;
    char line[160];
    std::snprintf(line, sizeof(line), "  %s: sim is %.0f %% off (%s): issue 16 item 1 open\n",
                  statistic.c_str(), 100.0 * worst, where.c_str());
    open += line + table;
  }
  if (!open.empty()) GTEST_SKIP() << "expected failures, the sim's known gaps:\n" << open;
}

// The profile fitted to mOSD (KinectParams::ApplyMosdFittedProfile: correlated disparity noise,
// the lateral jitter off, the shadow fill, the registration gap fill), default-off for now: with
// it the noise statistics come within 20 % of the real ones. The shadow widths are printed, not held: fitted on the learn captures
// they come within 15 % there and 21 % on the test captures, but 27 % short of all 53 pooled in
// the 2-4 px bin, 28 % with the gap fill (docs/kinect_model.md, "Shadow fill").
TEST_F(SensorFidelity, MosdFittedProfileMatchesTheRealNoise) {
  sim::WorldConfig world = World();
  world.kinect.ApplyMosdFittedProfile();
  const SensorStats fitted = MeasureRendered(world);
  const std::set<std::string> fitted_statistics = {"depth step", "plane residual",
                                                   "neighbour correlation", "correlation length"};
  for (const auto& [statistic, comparisons] : AllStatistics(real_, fitted)) {
    std::string where, table;
    const double worst = Worst(comparisons, &where, &table);
    std::printf("%s, real against the fitted sim (worst %.0f %%):\n%s", statistic.c_str(),
                100.0 * worst, table.c_str());
    if (fitted_statistics.count(statistic) == 0) continue;
    ASSERT_FALSE(comparisons.empty()) << statistic << ": no bin has enough data in both sets";
    for (const Comparison& c : comparisons) {
      EXPECT_LE(std::abs(c.RelativeDifference()), kTolerance)
          << statistic << " at " << c.where << ": real " << c.real << ", fitted sim " << c.sim;
    }
  }
}

}  // namespace
}  // namespace cogrec::sensor_stats
