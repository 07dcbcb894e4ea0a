#pragma once

#include <string>
#include <vector>

#include "recognition/feature_models.h"
#include "search/detection_model.h"
#include "sim/gl/gl_context.h"
#include "sim/world_config.h"

namespace cogrec::training {

// Measures the search's detection model d(c, s) on the test bench: the target alone on the
// table, seen from a given distance, viewing angle and light, recognised with the trained models.

struct CalibrationParams {
  // Bins of the table, as in search/detection_model_provisional.yaml. Distance is from the RGB
  // camera to the target's mid-height [m]; the viewing angle is that line of sight below the
  // horizontal [deg], as search::ViewingAngleRad measures it; light is the factor on every light
  // and the ambient level of the world (1 = as in the file, the well-lit end of the table).
  // The angles this robot can reach (its tilt stops at 60 deg) and the distances the Kinect
  // covers; steep angles at long range are out of reach (the table would be below the floor) and
  // take the nearest measured bin.
  std::vector<double> distance_bins_m = {0.9, 1.2, 1.6, 2.2, 3.0, 4.0};
  std::vector<double> angle_bins_deg = {0, 10, 20, 30, 45, 60};
  std::vector<double> light_bins = {0.2, 0.6, 1.0};
  // Base positions evenly around the table per bin, the first on the side of the robot start.
  int azimuths = 4;
  // A look detects the target when the target's segment has at least this posterior of being
  // the target: the errand loop's candidate threshold (errand::ErrandParams), so that d(c, s) is
  // the chance that one look makes the target a candidate the search follows up.
  double min_posterior = 0.05;
  // The table is raised or lowered to set the viewing angle; heights outside this range [m]
  // leave the bin without a renderable view.
  double min_table_height_m = 0.1;
  double max_table_height_m = 1.6;
  // Each bin's looks are also taken with this many other catalogue objects around the target
  // (drawn from the seed), each on the camera side of one azimuth's line of sight and shifted
  // sideways so that it hides part of the target from there; the rate counts both kinds of
  // look. 0: the target alone only.
  int neighbours = 0;
  std::string algorithm = "sift";
  unsigned seed = 3;
  sim::GlContextKind context = sim::GlContextKind::kOsmesa;

  // False, with a message naming the field and the rule, when a value is out of range.
  bool IsValid(std::string* error) const;
};

// One bin of the table and how it was measured.
struct CalibrationBin {
  double distance_m = 0.0;
  double angle_deg = 0.0;
  double light = 0.0;
  double table_height_m = 0.0;  // 0 when no table height reaches the bin
  int rendered = 0;             // looks rendered (poses where the base collides are skipped)
  int detected = 0;
  // Measured mean over the rendered looks, to show how close the bench came to the bin.
  double mean_distance_m = 0.0;
  double mean_angle_deg = 0.0;
  // Rate taken from the nearest measured bin (no look was rendered here).
  bool filled_from_nearest = false;
  double rate = 0.0;
};

struct CalibrationReport {
  std::vector<CalibrationBin> bins;  // distance-major, then angle, then light
  double seconds = 0.0;
};

// Renders `target` alone on the first table of `base_world` for every bin: the table height is
// set so that the camera, tilted by the bin's angle at the bin's distance, looks at the target's
// mid-height; the base stands at `azimuths` positions around the table. Rate = detections /
// rendered looks. A bin with no rendered look takes the rate of the nearest measured bin
// (distance in metres, angle in radians, light as is; ties to the earlier bin). Throws
// InputError when params are invalid, the world has no table, the target is unknown or has no
// model, or no bin could be rendered; GlContextError when the GL context cannot start.
search::DetectionModel CalibrateDetection(const sim::WorldConfig& base_world,
                                          const std::string& target,
                                          const recognition::ObjectModelSet& models,
                                          const CalibrationParams& params,
                                          CalibrationReport* report = nullptr);

// The model as a detection table file (cogrec_detection_table_v1, docs/search.md) that
// search::LoadDetectionModel reads back: `header` lines become leading comments.
std::string DetectionTableYaml(const search::DetectionModel& model, const std::string& source,
                               const std::vector<std::string>& header);

}  // namespace cogrec::training
