#pragma once

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "errand/errand_loop.h"
#include "recognition/recognizer.h"
#include "search/object_search.h"

namespace cogrec::errand {

// Pictures for people, BGR, of what recognition saw and what the search believes.

// The RGB image with every segment tinted and outlined as SegmentIdsOverRgb draws them
// (frame_io/preview.h, one palette for every segment picture), its id at its centroid, occlusion
// boundary cells as red rings, and object `highlight` (0: none) boxed in yellow with
// `highlight_label`.
cv::Mat DrawSegments(const std::vector<std::uint8_t>& rgb, int width, int height,
                     const recognition::RecognitionResult& result, int highlight = 0,
                     const std::string& highlight_label = "");

// A top-down view of the room [px per m], x to the right, y up, with the tables.
class TopDownView {
 public:
  TopDownView(const search::SearchWorld& world, double px_per_m);
  cv::Mat& image() { return image_; }
  cv::Point ToPixel(const Eigen::Vector2d& xy_W) const;
  // The search space's probability, the darkest red at the most probable column, summed over each
  // column's cells; `marked` cells (e.g. the occluded area) as magenta dots.
  void DrawBelief(const search::SearchSpace& space, const std::vector<int>& marked);
  // An upright box's footprint.
  void DrawBox(const search::Box3d& box, const cv::Scalar& bgr, int thickness);
  // The camera's horizontal field of view out to its range, and the base.
  void DrawCamera(const search::CameraModel& camera, const BasePose2d& base,
                  const RigidTransform& X_WC, const cv::Scalar& bgr, const std::string& label);
  void DrawCross(const Eigen::Vector2d& xy_W, const cv::Scalar& bgr, const std::string& label);
  // A legend line at the bottom, one per call, from the bottom up.
  void Legend(const std::string& text, const cv::Scalar& bgr);

 private:
  search::SearchWorld world_;
  double px_per_m_;
  int margin_px_ = 20;
  int legend_lines_ = 0;
  cv::Mat image_;
};

// The belief after one look: Ω's probability, the occluded area in view, the registered boxes
// (candidates in yellow), the camera's field of view and the base.
cv::Mat DrawBeliefMap(const LookRecord& look, const search::SearchWorld& world,
                      const search::CameraModel& camera);

// The whole run: every pose with its field of view and number, the path driven between them, the
// estimate and (when known) the true position of the target.
cv::Mat DrawTrajectory(const search::SearchWorld& world, const search::CameraModel& camera,
                       const ErrandResult& result, const BasePose2d& start,
                       const std::optional<Eigen::Vector3d>& truth_W);

}  // namespace cogrec::errand
