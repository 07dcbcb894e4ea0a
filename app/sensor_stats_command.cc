// cogrec sensor-stats: statistics of depth images from real captures and rendered frames, side by
// side (docs/kinect_model.md, "Measuring the sensor").
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "app/json_file.h"
#include "app/rendered_views.h"
#include "core/input_error.h"
#include "sensor_stats/depth_sources.h"
#include "sensor_stats/sensor_stats.h"
#include "sim/world_config.h"

namespace cogrec::app {
namespace {

struct SensorStatsFlags {
  std::vector<std::string> inputs;
  RenderedViewFlags views;
  bool ideal = false;
  int window_px = 11;
  std::string json;
};

struct NamedSet {
  std::string name;
  std::vector<std::string> sources;
  sensor_stats::SensorStats stats;
};

// NAME=PATH arguments in order; a repeated NAME adds to its set; a PATH alone is its own name.
std::vector<NamedSet> ParseSets(const std::vector<std::string>& inputs) {
  std::vector<NamedSet> sets;
  for (const std::string& input : inputs) {
    const std::size_t eq = input.find('=');
    const std::string name = eq == std::string::npos ? input : input.substr(0, eq);
    const std::string path = eq == std::string::npos ? input : input.substr(eq + 1);
    if (name.empty() || path.empty()) {
      throw InputError("sensor-stats: '" + input + "': expected NAME=PATH or PATH");
    }
    auto it = std::find_if(sets.begin(), sets.end(),
                           [&](const NamedSet& s) { return s.name == name; });
    if (it == sets.end()) it = sets.insert(sets.end(), NamedSet{name, {}, {}});
    for (std::string& source : sensor_stats::DepthSources(path)) it->sources.push_back(source);
  }
  return sets;
}

std::string Cell(double value, const char* format) {
  if (!std::isfinite(value)) return "-";
  char text[32];
  std::snprintf(text, sizeof(text), format, value);
  return text;
}

// One table row a statistic and bin: the value of each set, then each set's difference from the
// first in per cent.
void PrintRow(const std::string& label, const std::vector<double>& values, const char* format) {
  bool any = false;
  for (double v : values) any = any || std::isfinite(v);
  if (!any) return;
  std::printf("%-38s", label.c_str());
  for (double v : values) std::printf(" %10s", Cell(v, format).c_str());
  for (std::size_t k = 1; k < values.size(); ++k) {
    const double diff = 100.0 * (values[k] - values[0]) / std::abs(values[0]);
    std::printf(" %9s%%", std::isfinite(diff) ? Cell(diff, "%+.0f").c_str() : "-");
  }
  std::printf("\n");
}

void PrintTable(const std::vector<NamedSet>& sets) {
  std::printf("%-38s", "statistic");
  for (const NamedSet& set : sets) std::printf(" %10s", set.name.c_str());
  for (std::size_t k = 1; k < sets.size(); ++k) {
    std::printf(" %10s", ("vs " + sets[0].name).substr(0, 10).c_str());
  }
  std::printf("\n");
  auto column = [&](const std::function<double(const sensor_stats::SensorStats&)>& get) {
    std::vector<double> values;
    for (const NamedSet& set : sets) values.push_back(get(set.stats));
    return values;
  };
  PrintRow("images", column([](const auto& s) { return double(s.images); }), "%.0f");
  using Bin = sensor_stats::RangeBinStats;
  const std::vector<std::pair<std::string, std::function<double(const Bin&)>>> per_bin = {
      {"depth step [mm]", [](const Bin& b) { return 1e3 * b.depth_step_m; }},
      {"plane residual rms [mm]", [](const Bin& b) { return 1e3 * b.plane_residual_m; }},
      {"neighbour correlation", [](const Bin& b) { return b.neighbour_correlation; }},
      {"correlation length [px]", [](const Bin& b) { return b.correlation_length_px; }},
      {"holes on surfaces [%]", [](const Bin& b) { return 100.0 * b.HoleFraction(); }},
      {"flying px / 100 edge px", [](const Bin& b) { return b.FlyingPer100EdgePx(); }}};
  const std::vector<const char*> formats = {"%.2f", "%.2f", "%.2f", "%.2f", "%.3f", "%.2f"};
  const std::size_t bins = sets.front().stats.bins.size();
  for (std::size_t s = 0; s < per_bin.size(); ++s) {
    for (std::size_t k = 0; k < bins; ++k) {
      const Bin& first = sets.front().stats.bins[k];
      char label[64];
      std::snprintf(label, sizeof(label), "%s %.2f-%.2f m", per_bin[s].first.c_str(), first.lo_m,
                    first.hi_m);
      PrintRow(label, column([&](const auto& st) { return per_bin[s].second(st.bins[k]); }),
               formats[s]);
    }
  }
  for (std::size_t k = 0; k < sets.front().stats.shadows.size(); ++k) {
    const sensor_stats::ShadowBinStats& first = sets.front().stats.shadows[k];
    char label[64];
    std::snprintf(label, sizeof(label), "shadow width [px], predicted %.0f-%.0f", first.lo_px,
                  first.hi_px);
    PrintRow(label, column([&](const auto& st) { return st.shadows[k].mean_measured_px; }), "%.2f");
    std::snprintf(label, sizeof(label), "  mean predicted [px] (edges)");
    PrintRow(label, column([&](const auto& st) { return st.shadows[k].mean_predicted_px; }),
             "%.2f");
  }
  using Border = sensor_stats::BorderStats;
  const std::vector<std::pair<std::string, double Border::*>> sides = {
      {"border without depth, left [px]", &Border::left_px},
      {"border without depth, right [px]", &Border::right_px},
      {"border without depth, top [px]", &Border::top_px},
      {"border without depth, bottom [px]", &Border::bottom_px}};
  for (const auto& entry : sides) {
    // A named member pointer, not a structured binding: clang 14 cannot capture those.
    const double Border::*side = entry.second;
    PrintRow(entry.first, column([&](const auto& st) { return st.border.*side; }), "%.0f");
  }
}

nlohmann::json Finite(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

nlohmann::json StatsJson(const NamedSet& set) {
  nlohmann::json j = {{"name", set.name}, {"images", set.stats.images}, {"sources", set.sources}};
  for (const sensor_stats::RangeBinStats& b : set.stats.bins) {
    nlohmann::json lags = nlohmann::json::array();
    for (double c : b.correlation_by_lag) lags.push_back(Finite(c));
    j["bins"].push_back({{"lo_m", b.lo_m},
                         {"hi_m", b.hi_m},
                         {"pixels", b.pixels},
                         {"depth_step_m", Finite(b.depth_step_m)},
                         {"windows", b.windows},
                         {"plane_residual_m", Finite(b.plane_residual_m)},
                         {"flat_windows", b.flat_windows},
                         {"neighbour_correlation", Finite(b.neighbour_correlation)},
                         {"correlation_length_px", Finite(b.correlation_length_px)},
                         {"correlation_by_lag", lags},
                         {"hole_pixels", b.hole_pixels},
                         {"hole_fraction", Finite(b.HoleFraction())},
                         {"edge_pixels", b.edge_pixels},
                         {"flying_pixels", b.flying_pixels},
                         {"flying_per_100_edge_px", Finite(b.FlyingPer100EdgePx())}});
  }
  for (const sensor_stats::ShadowBinStats& s : set.stats.shadows) {
    j["shadows"].push_back({{"predicted_lo_px", s.lo_px},
                            {"predicted_hi_px", s.hi_px},
                            {"edges", s.edges},
                            {"mean_predicted_px", Finite(s.mean_predicted_px)},
                            {"mean_measured_px", Finite(s.mean_measured_px)}});
  }
  const sensor_stats::BorderStats& border = set.stats.border;
  j["border"] = {{"left_px", Finite(border.left_px)},     {"right_px", Finite(border.right_px)},
                 {"top_px", Finite(border.top_px)},       {"bottom_px", Finite(border.bottom_px)},
                 {"left_per_image", border.left},         {"right_per_image", border.right},
                 {"top_per_image", border.top},           {"bottom_per_image", border.bottom}};
  return j;
}

// The randomized cluttered tables of evaluate-segmentation --rendered, as the set "rendered".
NamedSet RenderedSet(const SensorStatsFlags& flags, const sensor_stats::SensorStatsParams& params) {
  const training::ClutterViewParams view_params = flags.views.Params();
  const training::ClutterGenerator generator(sim::LoadWorldConfig(flags.views.world), view_params);
  sim::TestBenchOptions options;
  options.context = view_params.context;
  if (flags.ideal) options.ideal = true;
  NamedSet set{"rendered", {}, {}};
  sensor_stats::SensorStatsAccumulator accumulator(params);
  for (int k = 0; k < view_params.views; ++k) {
    set.sources.push_back("rendered view " + std::to_string(k));
    accumulator.Add(sensor_stats::DepthImageFromFrame(
        training::RenderClutterView(generator, k, options).frame, set.sources.back()));
  }
  set.stats = accumulator.Finish();
  return set;
}

int RunSensorStats(const SensorStatsFlags& flags) {
  if (flags.inputs.empty() && flags.views.rendered == 0) {
    throw InputError("sensor-stats: give at least one NAME=PATH or --rendered N");
  }
  if (!flags.json.empty()) CheckJsonFolder(flags.json);
  sensor_stats::SensorStatsParams params;
  params.window_px = flags.window_px;
  params.max_lag_px = std::min(params.max_lag_px, flags.window_px - 1);
  std::vector<NamedSet> sets = ParseSets(flags.inputs);
  for (NamedSet& set : sets) {
    sensor_stats::SensorStatsAccumulator accumulator(params);
    for (const std::string& source : set.sources) {
      accumulator.Add(sensor_stats::LoadDepthImage(source));
    }
    set.stats = accumulator.Finish();
  }
  if (flags.views.rendered > 0) sets.push_back(RenderedSet(flags, params));
  PrintTable(sets);
  if (!flags.json.empty()) {
    nlohmann::json root = {{"window_px", params.window_px}, {"bin_width_m", params.bin_width_m}};
    for (const NamedSet& set : sets) root["sets"].push_back(StatsJson(set));
    WriteJsonFile(flags.json, root);
  }
  return 0;
}

}  // namespace

Action AddSensorStatsCommand(CLI::App* command) {
  auto flags = std::make_shared<SensorStatsFlags>();
  auto options = std::make_shared<CommandOptions>(command);
  options->Repeated("sets", &flags->inputs,
                    "NAME=PATH (or PATH): an organized PCD, a frame directory of `cogrec render`, "
                    "or a folder searched for both; a repeated NAME adds to its set");
  DeclareRenderedViewOptions(
      options.get(), &flags->views,
      "Also measure this many rendered views of randomized cluttered tables (as "
      "evaluate-segmentation --rendered draws them), as the set 'rendered'");
  options->Switch("--ideal", &flags->ideal, "Render the views with every Kinect effect off");
  options->Value("--window", &flags->window_px,
                 "Side of the square windows local planes are fitted on [px]")
      .ShowDefault()
      .AtLeast(3);
  options->Value("--json", &flags->json, "Also write every statistic to this JSON file");
  command->footer(
      "Prints per set, side by side: the depth step (quantisation), the local-plane residual and "
      "its neighbour correlation and correlation length per 0.25 m range bin, holes on surfaces, "
      "flying pixels per 100 edge pixels, and the projector shadow's width against the width "
      "predicted from the 7.5 cm baseline, and the band without depth along each side of the image; then each set's difference from the first in per cent. "
      "See docs/kinect_model.md for each definition.");
  return CheckedAction(options, [flags] { return RunSensorStats(*flags); });
}

}  // namespace cogrec::app
