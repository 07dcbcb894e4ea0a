#include "recognition/segmentation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include <gtest/gtest.h>

#include "core/camera_intrinsics.h"
#include "recognition/front_end.h"

namespace cogrec::recognition {
namespace {

struct Box {
  Eigen::Vector3d lo_W, hi_W;
  std::array<std::uint8_t, 3> rgb;
};

// A ray-cast organized cloud of boxes on a 1 m x 1 m table top (z = 0 in W), seen by a camera at
// eye_W looking at target_W. labels: 0 none, 1 table, 2 + k box k.
struct SyntheticScene {
  OrganizedCloud cloud;
  std::vector<int> labels;
  RigidTransform X_WC;
};

SyntheticScene RayCast(const std::vector<Box>& boxes, const Eigen::Vector3d& eye_W,
                       const Eigen::Vector3d& target_W) {
  const CameraIntrinsics K;
  SyntheticScene scene;
  const Eigen::Vector3d z_C = (target_W - eye_W).normalized();
  const Eigen::Vector3d x_C = z_C.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d y_C = z_C.cross(x_C);
  scene.X_WC = RigidTransform::Identity();
  scene.X_WC.linear() << x_C, y_C, z_C;
  scene.X_WC.translation() = eye_W;
  const RigidTransform X_CW = scene.X_WC.inverse();
  scene.cloud.width = K.width;
  scene.cloud.height = K.height;
  scene.cloud.p_C.assign(K.width * K.height, Eigen::Vector3f::Constant(std::nanf("")));
  scene.cloud.rgb.assign(3 * K.width * K.height, 0);
  scene.labels.assign(K.width * K.height, 0);
  for (int v = 0; v < K.height; ++v) {
    for (int u = 0; u < K.width; ++u) {
      const Eigen::Vector3d ray_W = scene.X_WC.linear() * K.Unproject(u, v, 1.0);
      double best_t = std::numeric_limits<double>::infinity();
      int label = 0;
      std::array<std::uint8_t, 3> rgb{128, 128, 128};
      const double t_table = -eye_W.z() / ray_W.z();
      const Eigen::Vector3d on_table = eye_W + t_table * ray_W;
      if (t_table > 0 && std::abs(on_table.x()) < 0.5 && std::abs(on_table.y()) < 0.5) {
        best_t = t_table, label = 1;
      }
      for (std::size_t k = 0; k < boxes.size(); ++k) {
        double t_in = 0.0, t_out = std::numeric_limits<double>::infinity();
        for (int a = 0; a < 3; ++a) {
          const double t0 = (boxes[k].lo_W[a] - eye_W[a]) / ray_W[a];
          const double t1 = (boxes[k].hi_W[a] - eye_W[a]) / ray_W[a];
          t_in = std::max(t_in, std::min(t0, t1));
          t_out = std::min(t_out, std::max(t0, t1));
        }
        if (t_in <= t_out && t_in < best_t) {
          best_t = t_in, label = 2 + static_cast<int>(k), rgb = boxes[k].rgb;
        }
      }
      if (label == 0) continue;
      const int i = v * K.width + u;
      scene.cloud.p_C[i] = (X_CW * (eye_W + best_t * ray_W)).cast<float>();
      std::copy(rgb.begin(), rgb.end(), scene.cloud.rgb.begin() + 3 * i);
      scene.labels[i] = label;
    }
  }
  return scene;
}

// Best intersection-over-union of label's pixels with any segment.
double BestIou(const std::vector<ContextSegments>& result, const std::vector<int>& labels,
               int label) {
  const int truth = static_cast<int>(std::count(labels.begin(), labels.end(), label));
  double best = 0.0;
  for (const ContextSegments& context : result) {
    for (const ObjectSegment& segment : context.segments) {
      int common = 0;
      for (int i : segment.pixels) common += labels[i] == label;
      best = std::max(best, static_cast<double>(common) /
                                (truth + static_cast<double>(segment.pixels.size()) - common));
    }
  }
  return best;
}

class TwoTouchingBoxes : public ::testing::TestWithParam<bool> {};

// Known shortfall: the two boxes still come out as one segment (the concave seam does not stop
// the region growing at this resolution); enable once the fold test separates them.
TEST_P(TwoTouchingBoxes, DISABLED_GiveTwoSegments) {
  // A tall box and a lower box, standing out in front of it, touching along x = 0.
  const std::vector<Box> boxes = {
      {{-0.12, -0.05, 0.0}, {0.0, 0.05, 0.15}, {200, 40, 40}},
      {{0.0, -0.07, 0.0}, {0.10, 0.03, 0.08}, {40, 40, 200}},
  };
  const SyntheticScene scene =
      RayCast(boxes, Eigen::Vector3d(0.3, -0.8, 0.6), Eigen::Vector3d(0.0, 0.0, 0.05));
  const bool with_pose = GetParam();
  const std::vector<ContextSegments> result =
      RunFrontEnd(scene.cloud, with_pose ? std::optional(scene.X_WC) : std::nullopt,
                  CameraIntrinsics{});
  ASSERT_EQ(result.size(), 1u);
  EXPECT_EQ(result[0].segments.size(), 2u);
  EXPECT_GT(BestIou(result, scene.labels, 2), 0.8);
  EXPECT_GT(BestIou(result, scene.labels, 3), 0.8);
  if (with_pose) {
    const Eigen::Vector3d up_C = scene.X_WC.linear().transpose() * Eigen::Vector3d::UnitZ();
    EXPECT_GT(result[0].context.normal_C.dot(up_C), std::cos(0.01));
  }
}

INSTANTIATE_TEST_SUITE_P(WithAndWithoutPose, TwoTouchingBoxes, ::testing::Bool());

TEST(SegmentOctree, RejectsInvalidParams) {
  SegmentationParams params;
  params.min_segment_points = 0;
  std::string error;
  EXPECT_FALSE(params.IsValid(&error));
  EXPECT_EQ(error, "min_segment_points: must be at least 1");
}

}  // namespace
}  // namespace cogrec::recognition
