#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/pose.h"
#include "recognition/recognizer.h"
#include "sim/robot_model.h"
#include "sim/world_config.h"

namespace cogrec::training {

// `base` with its room, first table (its top at `table_height_m` when given), robot, `object`
// alone at the table centre and every light and the ambient level scaled by `light_scale`.
sim::WorldConfig SoloWorld(const sim::WorldConfig& base, const std::string& object,
                           double light_scale, unsigned seed,
                           std::optional<double> table_height_m = std::nullopt);

// The tilt, within the head's range, that aims the RGB camera (pan 0) of the robot at base X_WB
// onto p_WTarget. The camera moves a little with the tilt: three fixed-point steps from
// `initial_tilt_rad` settle it.
double TiltOnto(const sim::RobotModel& robot, const RigidTransform& X_WB,
                const Eigen::Vector3d& p_WTarget, double initial_tilt_rad = 0.0);

// The recognized object whose segment covers most pixels of label 1 (the solo object), or
// nullptr when no segment touches it. `object_pixels` and `overlap_pixels`, when given, receive
// the label's pixel count and the chosen segment's share of it.
const recognition::RecognizedObject* MatchSoloObject(const recognition::RecognitionResult& result,
                                                     const std::vector<std::uint16_t>& labels,
                                                     int* object_pixels = nullptr,
                                                     int* overlap_pixels = nullptr);

// The solo object as training learns it: the segments of that best segment's context that lie
// mostly on label 1 (more than half their pixels), joined by recognizer.AnalyseJoined when the
// segmentation split the object by its own shape (a bowl's rim and inside), so that models learn
// whole objects; std::nullopt when no segment touches the label. `result`: recognizer.Recognize
// on `cloud` with intrinsics K. `overlap_pixels` receives the parts' share of the label.
std::optional<recognition::RecognizedObject> WholeSoloObject(
    const recognition::Recognizer& recognizer, const recognition::OrganizedCloud& cloud,
    const CameraIntrinsics& K, const recognition::RecognitionResult& result,
    const std::vector<std::uint16_t>& labels, int* object_pixels = nullptr,
    int* overlap_pixels = nullptr);

}  // namespace cogrec::training
