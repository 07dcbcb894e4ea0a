#include "errand/pictures.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/imgproc.hpp>

#include "frame_io/preview.h"

namespace cogrec::errand {
namespace {

const cv::Scalar kYellow(0, 220, 255), kMagenta(255, 0, 255), kGrey(90, 90, 90),
    kBlue(200, 90, 0), kGreen(0, 160, 0), kBlack(0, 0, 0), kRed(0, 0, 230);

std::string Format(const char* format, double a, double b = 0.0, double c = 0.0) {
  char text[160];
  std::snprintf(text, sizeof(text), format, a, b, c);
  return text;
}

void Text(cv::Mat* image, const std::string& text, cv::Point at, const cv::Scalar& bgr,
          double scale = 0.45) {
  cv::putText(*image, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, {255, 255, 255}, 3, cv::LINE_AA);
  cv::putText(*image, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, bgr, 1, cv::LINE_AA);
}

}  // namespace

cv::Mat DrawSegments(const std::vector<std::uint8_t>& rgb, int width, int height,
                     const recognition::RecognitionResult& result, int highlight,
                     const std::string& highlight_label) {
  const std::vector<std::uint16_t>& seg = result.segments_image;
  cv::Mat bgr = SegmentIdsOverRgb(rgb, width, height, std::vector<int>(seg.begin(), seg.end()));
  int lo_u = width, lo_v = height, hi_u = -1, hi_v = -1;
  for (int v = 0; v < height; ++v) {
    for (int u = 0; u < width; ++u) {
      if (highlight == 0 || seg[v * width + u] != highlight) continue;
      lo_u = std::min(lo_u, u), lo_v = std::min(lo_v, v);
      hi_u = std::max(hi_u, u), hi_v = std::max(hi_v, v);
    }
  }
  const CameraIntrinsics& K = result.observation.intrinsics;
  for (const recognition::RecognizedObject& object : result.objects) {
    const recognition::ContextSegments& context = result.front_end[object.context_index];
    for (const recognition::OcclusionBoundaryCell& cell : object.occlusion.cells) {
      const Eigen::Vector2d uv = K.Project(cell.p_C);
      cv::circle(bgr, cv::Point(std::lround(uv.x()), std::lround(uv.y())), 2, kRed, 1);
    }
    const Eigen::Vector3d& centroid = context.segments[object.segment_index].centroid_C;
    if (centroid.z() > 0.0) {
      const Eigen::Vector2d uv = K.Project(centroid);
      cv::putText(bgr, std::to_string(object.id),
                  cv::Point(std::lround(uv.x()), std::lround(uv.y())), cv::FONT_HERSHEY_SIMPLEX,
                  0.7, cv::Scalar(255, 255, 255), 2);
    }
  }
  if (hi_u >= 0) {
    cv::rectangle(bgr, {lo_u - 3, lo_v - 3}, {hi_u + 3, hi_v + 3}, kYellow, 2);
    Text(&bgr, highlight_label, {std::max(0, lo_u - 3), std::max(14, lo_v - 8)}, {0, 120, 160},
         0.6);
  }
  return bgr;
}

TopDownView::TopDownView(const search::SearchWorld& world, double px_per_m)
    : world_(world), px_per_m_(px_per_m) {
  const int w = static_cast<int>(std::lround(world.room_size_m.x() * px_per_m)) + 2 * margin_px_;
  const int h = static_cast<int>(std::lround(world.room_size_m.y() * px_per_m)) + 2 * margin_px_;
  image_ = cv::Mat(h, w, CV_8UC3, cv::Scalar(245, 245, 245));
  cv::rectangle(image_, ToPixel({0.0, 0.0}), ToPixel(world.room_size_m), kBlack, 2);
  for (const search::TableLayout& table : world.tables) {
    DrawBox(table.AsBox(), cv::Scalar(60, 100, 150), 2);
  }
  // A 0.5 m scale bar.
  const cv::Point a = ToPixel({0.1, 0.08}), b = ToPixel({0.6, 0.08});
  cv::line(image_, a, b, kBlack, 2);
  Text(&image_, "0.5 m", {a.x + 8, a.y - 6}, kBlack, 0.4);
}

cv::Point TopDownView::ToPixel(const Eigen::Vector2d& xy_W) const {
  return {margin_px_ + static_cast<int>(std::lround(xy_W.x() * px_per_m_)),
          image_.rows - margin_px_ - static_cast<int>(std::lround(xy_W.y() * px_per_m_))};
}

void TopDownView::DrawBelief(const search::SearchSpace& space, const std::vector<int>& marked) {
  std::vector<double> column_p(space.column_count(), 0.0);
  for (int c = 0; c < space.cell_count(); ++c) column_p[c / space.cells_per_column()] += space.p(c);
  const double max_p = std::max(1e-12, *std::max_element(column_p.begin(), column_p.end()));
  const double half = 0.5 * space.cell_size_m();
  for (int k = 0; k < space.column_count(); ++k) {
    const Eigen::Vector2d xy = space.columns()[k].xy_W;
    const double t = std::sqrt(column_p[k] / max_p);  // square root: faint mass stays visible
    const cv::Scalar colour(255 * (1 - t), 255 * (1 - t), 255 - 40 * t);
    cv::rectangle(image_, ToPixel(xy + Eigen::Vector2d(-half, -half)),
                  ToPixel(xy + Eigen::Vector2d(half, half)), colour, cv::FILLED);
  }
  std::vector<char> column_marked(space.column_count(), 0);
  for (int c : marked) column_marked[c / space.cells_per_column()] = 1;
  for (int k = 0; k < space.column_count(); ++k) {
    if (column_marked[k]) cv::circle(image_, ToPixel(space.columns()[k].xy_W), 1, kMagenta, -1);
  }
}

void TopDownView::DrawBox(const search::Box3d& box, const cv::Scalar& bgr, int thickness) {
  const double c = std::cos(box.yaw_rad), s = std::sin(box.yaw_rad);
  std::vector<cv::Point> corners;
  for (const auto& [a, b] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
    const double x = 0.5 * a * box.size_m.x(), y = 0.5 * b * box.size_m.y();
    corners.push_back(
        ToPixel({box.center_W.x() + c * x - s * y, box.center_W.y() + s * x + c * y}));
  }
  cv::polylines(image_, corners, true, bgr, thickness, cv::LINE_AA);
}

void TopDownView::DrawCamera(const search::CameraModel& camera, const BasePose2d& base,
                             const RigidTransform& X_WC, const cv::Scalar& bgr,
                             const std::string& label) {
  const Eigen::Vector3d forward = X_WC.linear().col(2);
  const double heading = std::atan2(forward.y(), forward.x());
  const Eigen::Vector2d eye = X_WC.translation().head<2>();
  const double reach = std::min(camera.max_range_m, 1.6);
  for (double side : {-0.5, 0.5}) {
    const double a = heading + side * camera.fov_h_rad;
    cv::line(image_, ToPixel(eye), ToPixel(eye + reach * Eigen::Vector2d(std::cos(a), std::sin(a))),
             bgr, 1, cv::LINE_AA);
  }
  cv::circle(image_, ToPixel({base.x_m, base.y_m}),
             static_cast<int>(std::lround(camera.base_radius_m * px_per_m_)), bgr, 2, cv::LINE_AA);
  const Eigen::Vector2d nose =
      Eigen::Vector2d(base.x_m, base.y_m) +
      camera.base_radius_m * Eigen::Vector2d(std::cos(base.yaw_rad), std::sin(base.yaw_rad));
  cv::line(image_, ToPixel({base.x_m, base.y_m}), ToPixel(nose), bgr, 2, cv::LINE_AA);
  if (!label.empty()) {
    const cv::Point at = ToPixel({base.x_m, base.y_m});
    Text(&image_, label, {at.x - 5, at.y + 5}, bgr, 0.55);
  }
}

void TopDownView::DrawCross(const Eigen::Vector2d& xy_W, const cv::Scalar& bgr,
                            const std::string& label) {
  cv::drawMarker(image_, ToPixel(xy_W), bgr, cv::MARKER_CROSS, 14, 2);
  if (!label.empty()) Text(&image_, label, ToPixel(xy_W) + cv::Point(8, -8), bgr, 0.4);
}

void TopDownView::Legend(const std::string& text, const cv::Scalar& bgr) {
  ++legend_lines_;
  Text(&image_, text, {margin_px_ + 4, margin_px_ + 14 * legend_lines_}, bgr, 0.4);
}

cv::Mat DrawBeliefMap(const LookRecord& look, const search::SearchWorld& world,
                      const search::CameraModel& camera) {
  TopDownView view(world, 250.0);
  view.DrawBelief(look.search.space(), look.summary.occluded_in_view);
  for (const search::ObjectRegistry::Entry& entry : look.search.registry().entries()) {
    const bool candidate = entry.object.candidate;
    view.DrawBox(entry.box, candidate ? kYellow : kBlue, candidate ? 2 : 1);
  }
  view.DrawCamera(camera, look.step.base, look.step.X_WC, kGreen,
                  std::to_string(look.step.pose));
  view.Legend(Format("pose %.0f: belief after the look (red: probable), P(unseen) %.3f",
                     look.step.pose, look.step.remaining_mass),
              kBlack);
  view.Legend(Format("magenta: occluded area in view (%.0f cells); blue: objects; yellow: "
                     "candidates",
                     look.step.occluded_cells),
              kBlack);
  return view.image();
}

cv::Mat DrawTrajectory(const search::SearchWorld& world, const search::CameraModel& camera,
                       const ErrandResult& result, const BasePose2d& start,
                       const std::optional<Eigen::Vector3d>& truth_W) {
  TopDownView view(world, 250.0);
  Eigen::Vector2d previous(start.x_m, start.y_m);
  // The path driven: the base's stops between straight motions, then the pose.
  for (const ErrandStep& step : result.steps) {
    std::vector<Eigen::Vector2d> stops = step.path_xy_W;
    stops.emplace_back(step.base.x_m, step.base.y_m);
    for (const Eigen::Vector2d& here : stops) {
      cv::line(view.image(), view.ToPixel(previous), view.ToPixel(here), kGrey, 2, cv::LINE_AA);
      previous = here;
    }
  }
  for (const ErrandStep& step : result.steps) {
    const bool last = &step == &result.steps.back();
    view.DrawCamera(camera, step.base, step.X_WC, last && result.found ? kGreen : kBlue,
                    std::to_string(step.pose));
  }
  if (truth_W) view.DrawCross(truth_W->head<2>(), kBlack, "truth");
  if (result.estimate_W) view.DrawCross(result.estimate_W->head<2>(), kRed, "estimate");
  view.Legend(result.found ? Format("found after %.0f poses, path %.2f m",
                                    static_cast<double>(result.steps.size()), result.path_length_m)
                           : Format("not found after %.0f poses, path %.2f m",
                                    static_cast<double>(result.steps.size()),
                                    result.path_length_m),
              kBlack);
  return view.image();
}

}  // namespace cogrec::errand
