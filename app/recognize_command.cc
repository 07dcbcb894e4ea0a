#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "app/commands.h"
#include "app/json_file.h"
#include "core/atomic_output.h"
#include "core/input_error.h"
#include "errand/pictures.h"
#include "frame_io/frame_dir.h"
#include "frame_io/preview.h"
#include "recognition/cloud_io.h"
#include "recognition/feature_models.h"
#include "recognition/recognizer.h"

namespace cogrec::app {
namespace {

namespace fs = std::filesystem;
using recognition::Feature;
using recognition::ImageSide;
using recognition::Layer;
using Clock = std::chrono::steady_clock;

constexpr char kModelsNote[] =
    "no --models given: objects are measured but not classified, so likelihoods, best_match and "
    "posteriors are null";

struct RecognizeFlags {
  std::string frame;
  std::string cloud;
  std::string target;
  std::string models;
  std::string out;
};

double MsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

nlohmann::json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
nlohmann::json Vec(const Eigen::Vector2d& v) { return {v.x(), v.y()}; }

// The input, read: the cloud and what is known of the camera.
struct Input {
  recognition::OrganizedCloud cloud;
  std::optional<RigidTransform> X_WC;
  std::optional<CameraIntrinsics> intrinsics;
  nlohmann::json description;
};

Input ReadInput(const RecognizeFlags& flags) {
  Input input;
  if (!flags.frame.empty()) {
    const RgbdFrame frame = ReadFrameDir(flags.frame);
    input.cloud = recognition::CloudFromFrame(frame);
    input.X_WC = frame.X_WC;
    input.intrinsics = frame.rgb_intrinsics;
    input.description = {{"frame", flags.frame}};
  } else {
    input.cloud = recognition::LoadOrganizedPcd(flags.cloud);
    input.description = {{"cloud", flags.cloud}};
  }
  return input;
}

void CheckFlags(const RecognizeFlags& flags) {
  if (flags.frame.empty() == flags.cloud.empty()) {
    throw InputError("recognize: give exactly one of --frame DIR or --cloud FILE.pcd");
  }
  if (!flags.models.empty() && !fs::is_regular_file(flags.models)) {
    throw InputError("--models " + flags.models + ": no such file");
  }
  const fs::path out(flags.out);
  if (fs::exists(out) && !(fs::is_directory(out) && (fs::is_empty(out) ||
                                                     fs::exists(out / "recognition.json")))) {
    throw InputError(flags.out +
                     ": exists and is not a recognition output directory; choose another --out");
  }
}

nlohmann::json GeometricJson(const recognition::GeometricFeatures& features) {
  nlohmann::json j;
  const auto values = features.AsArray();
  for (int k = 0; k < recognition::GeometricFeatures::kCount; ++k) {
    j[recognition::GeometricFeatures::kNames[k]] = values[k];
  }
  return j;
}

nlohmann::json ColourJson(const std::vector<recognition::ColourCluster>& clusters) {
  nlohmann::json j = nlohmann::json::array();
  for (const recognition::ColourCluster& c : clusters) {
    j.push_back({{"mean_hue_rad", c.mean_hue_rad},
                 {"mean_saturation", c.mean_saturation},
                 {"scale", c.scale},
                 {"orientation_rad", c.orientation_rad},
                 {"photometric_ratio", c.photometric_ratio},
                 {"pixel_fraction", c.pixel_fraction},
                 {"scattering_index", c.scattering_index},
                 {"achromatic", c.achromatic}});
  }
  return j;
}

nlohmann::json ObjectJson(const recognition::RecognitionResult& result,
                          const recognition::RecognizedObject& object,
                          const std::map<std::pair<int, int>, int>& object_of_segment,
                          bool with_target) {
  const ObservedObject& observed = result.observation.objects[object.id - 1];
  const recognition::ContextSegments& context = result.front_end[object.context_index];
  const recognition::ObjectSegment& segment = context.segments[object.segment_index];
  const RigidTransform& X_WC = result.observation.X_WC;
  const recognition::OcclusionSummary& s = object.occlusion.summary;

  nlohmann::json cells = nlohmann::json::array();
  for (const recognition::OcclusionBoundaryCell& cell : object.occlusion.cells) {
    const auto occluder = object_of_segment.find({object.context_index, cell.occluder_segment_id});
    cells.push_back({{"p_W", Vec(X_WC * cell.p_C)},
                     {"side", recognition::ToString(cell.side)},
                     {"layer", recognition::ToString(cell.layer)},
                     {"d1_m", cell.d1_m},
                     {"d2_m", cell.d2_m},
                     {"occluder_id", occluder == object_of_segment.end()
                                         ? nlohmann::json(nullptr)
                                         : nlohmann::json(occluder->second)}});
  }
  nlohmann::json sides, layers, confidence;
  for (int k = 0; k < recognition::kImageSideCount; ++k) {
    sides[std::string(recognition::ToString(static_cast<ImageSide>(k)))] = s.side_fraction[k];
  }
  for (int k = 0; k < recognition::kLayerCount; ++k) {
    layers[std::string(recognition::ToString(static_cast<Layer>(k)))] = s.layer_fraction[k];
  }
  nlohmann::json occlusion_confidence, environment_confidence;
  for (int f = 0; f < recognition::kFeatureCount; ++f) {
    const std::string name(recognition::ToString(static_cast<Feature>(f)));
    confidence[name] = object.confidence[f];
    occlusion_confidence[name] = object.occlusion_confidence[f];
    environment_confidence[name] = object.environment_confidence[f];
  }
  nlohmann::json j = {
      {"id", object.id},
      {"context_id", observed.context_id},
      {"point_count", observed.point_count},
      {"centroid_C", Vec(segment.centroid_C)},
      {"centroid_W", Vec(X_WC * segment.centroid_C)},
      {"box",
       {{"center_W", Vec(observed.center_W)},
        {"width_m", observed.width_m},
        {"depth_m", observed.depth_m},
        {"height_m", observed.height_m},
        {"yaw_rad", observed.yaw_rad}}},
      {"geometric_features", GeometricJson(object.features.geometric)},
      {"colour_clusters", ColourJson(object.features.colour)},
      {"sift_keypoint_count", object.features.sift.count()},
      {"occlusion",
       {{"occluded", observed.occluded},
        {"boundary_cell_count", s.boundary_cell_count},
        {"silhouette_cell_count", s.silhouette_cell_count},
        {"occluded_fraction", s.occluded_fraction},
        {"side_fraction", sides},
        {"layer_fraction", layers},
        {"top_occluded", s.top_occluded},
        {"bottom_occluded", s.bottom_occluded},
        {"cells", cells}}},
      {"feature_confidence", confidence},
      {"occlusion_confidence", occlusion_confidence},
      {"environment_confidence", environment_confidence},
      {"environment",
       {{"distance_m", object.environment.distance_m},
        {"depth_noise_m", object.environment.depth_noise_m},
        {"mean_saturation", object.environment.mean_saturation},
        {"colour_separation", object.environment.colour_separation}}},
      {"feature_likelihoods", nullptr},
      {"posteriors", nullptr},
      {"best_match", nullptr},
      {"best_posterior", nullptr},
  };
  if (with_target) j["target_posterior"] = nullptr;
  if (object.best_model >= 0) {
    // Rows: the nine geometric numbers, colour, SIFT; each scaled by its feature confidence.
    nlohmann::json posteriors;
    const recognition::FeatureLikelihoods& l = object.likelihoods;
    for (std::size_t i = 0; i < l.objects.size(); ++i) posteriors[l.objects[i]] = object.posteriors[i];
    j["feature_likelihoods"] = LikelihoodsJson(l);
    j["posteriors"] = posteriors;
    j["best_match"] = observed.best_match;
    j["best_posterior"] = observed.best_posterior;
    if (with_target) j["target_posterior"] = observed.target_posterior;
  }
  return j;
}

nlohmann::json RecognitionJson(const RecognizeFlags& flags, const Input& input,
                               const recognition::RecognitionResult& result) {
  const SceneObservation& observation = result.observation;
  nlohmann::json j;
  j["input"] = input.description;
  j["world_frame"] = result.world_known ? "world" : "camera_levelled";
  j["world_frame_note"] =
      result.world_known
          ? "W is the world frame of the frame's X_WC"
          : "no camera pose: W is the camera's frame levelled by the first context: origin below "
            "the camera on the table plane, z up along the table normal, x along the camera's x "
            "projected on the table";
  j["X_WC"] = TransformToJson(observation.X_WC);
  const CameraIntrinsics& K = observation.intrinsics;
  j["intrinsics"] = {{"width", K.width}, {"height", K.height}, {"fx", K.fx},
                     {"fy", K.fy},       {"cx", K.cx},         {"cy", K.cy},
                     {"fitted", !input.intrinsics.has_value()}};
  j["illumination"] = observation.illumination;
  j["light"] = {{"gain", result.environment.gain},
                {"mean_level", result.environment.mean_level},
                {"noise_pairs", result.environment.noise_pairs}};
  j["target"] = flags.target.empty() ? nlohmann::json(nullptr) : nlohmann::json(flags.target);
  j["models"] = flags.models.empty() ? nlohmann::json(nullptr) : nlohmann::json(flags.models);
  if (flags.models.empty()) j["note"] = kModelsNote;

  nlohmann::json contexts = nlohmann::json::array();
  for (const ContextObservation& context : observation.contexts) {
    nlohmann::json hull = nlohmann::json::array(), seen = nlohmann::json::array();
    for (const Eigen::Vector2d& p : context.hull_xy_W) hull.push_back(Vec(p));
    for (const Eigen::Vector2d& p : context.seen_surface_xy_W) seen.push_back(Vec(p));
    contexts.push_back({{"id", context.id},
                        {"normal_W", Vec(context.normal_W)},
                        {"offset_m", context.offset_m},
                        {"height_m", context.height_m},
                        {"hull_xy_W", hull},
                        {"seen_surface_xy_W", seen}});
  }
  j["contexts"] = contexts;

  std::map<std::pair<int, int>, int> object_of_segment;
  for (const recognition::RecognizedObject& object : result.objects) {
    const int segment_id =
        result.front_end[object.context_index].segments[object.segment_index].id;
    object_of_segment[{object.context_index, segment_id}] = object.id;
  }
  nlohmann::json objects = nlohmann::json::array();
  for (const recognition::RecognizedObject& object : result.objects) {
    objects.push_back(ObjectJson(result, object, object_of_segment, !flags.target.empty()));
  }
  j["objects"] = objects;
  nlohmann::json boundary = nlohmann::json::array();
  for (const Eigen::Vector3d& p : observation.occlusion_boundary_cells_W) boundary.push_back(Vec(p));
  j["occlusion_boundary_cells_W"] = boundary;
  return j;
}

int RunRecognize(const RecognizeFlags& flags) {
  CheckFlags(flags);
  const auto read_start = Clock::now();
  const Input input = ReadInput(flags);
  const double read_ms = MsSince(read_start);
  std::optional<recognition::ObjectModelSet> models;
  if (!flags.models.empty()) models = recognition::ReadObjectModels(flags.models);
  if (!flags.target.empty() && !models) {
    throw InputError("--target " + flags.target + " needs --models FILE to compute posteriors");
  }
  const recognition::Recognizer recognizer({}, std::move(models), flags.target);
  const recognition::RecognitionResult result =
      recognizer.Recognize(input.cloud, input.X_WC, input.intrinsics);

  const auto write_start = Clock::now();
  nlohmann::json json = RecognitionJson(flags, input, result);
  nlohmann::json timings;
  timings["read"] = read_ms;
  double total = 0.0;
  for (const recognition::StageTiming& t : result.timings) timings[t.stage] = t.ms, total += t.ms;
  timings["recognition_total"] = total;

  WriteAtomically(flags.out, OutputKind::kDirectory, [&](const fs::path& staging) {
    cv::Mat segments(input.cloud.height, input.cloud.width, CV_16UC1,
                     const_cast<std::uint16_t*>(result.segments_image.data()));
    WriteImage(staging / "segments.png", segments);
    WriteImage(staging / "segments_preview.png",
               errand::DrawSegments(input.cloud.rgb, input.cloud.width, input.cloud.height,
                                    result));
    timings["write"] = MsSince(write_start);
    json["timings_ms"] = timings;
    std::ofstream out(staging / "recognition.json");
    out << json.dump(2) << "\n";
    out.close();
    if (!out) throw InputError((staging / "recognition.json").string() + ": cannot write");
  });
  int occluded = 0;
  for (const ObservedObject& object : result.observation.objects) occluded += object.occluded;
  std::printf("wrote %s (%zu contexts, %zu objects, %d occluded; recognition %.1f ms)\n",
              flags.out.c_str(), result.observation.contexts.size(),
              result.observation.objects.size(), occluded, total);
  return 0;
}

}  // namespace

Action AddRecognizeCommand(CLI::App* recognize) {
  auto flags = std::make_shared<RecognizeFlags>();
  auto options = std::make_shared<CommandOptions>(recognize);
  CommandOptions::Option& frame =
      options->Value("--frame", &flags->frame, "Frame directory written by `cogrec render`");
  options->Value("--cloud", &flags->cloud,
                 "Organized PCD (x y z and rgb or rgba, camera optical frame), e.g. a Kinect "
                 "capture")
      .Excludes(frame);
  options->Value("--target", &flags->target, "Name of the searched catalogue object");
  options->Value("--models", &flags->models, "Trained object models file");
  options->Value("--out", &flags->out, "Output directory (written whole or not at all)")
      .Required();
  recognize->footer(
      "Writes DIR/recognition.json (contexts and objects in W, occlusion boundary cells, feature "
      "confidences, timings per stage in ms), DIR/segments.png (16-bit, 0 = no object, k = "
      "object k of the json) and DIR/segments_preview.png (RGB with the objects outlined and "
      "their occlusion boundary cells as red rings). Without a camera pose (--cloud), W is the "
      "camera frame levelled by the table.");
  return CheckedAction(options, [flags] { return RunRecognize(*flags); });
}

}  // namespace cogrec::app
