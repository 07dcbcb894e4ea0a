// Contract test of the renderer on each GL context (OSMesa and EGL): geometry, labels, light.
#include "sim/renderer.h"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "core/input_error.h"
#include "sim/mesh.h"
#include "tests/sim/render_rig.h"

namespace cogrec::sim {

// Test names and messages show the context by name.
void PrintTo(GlContextKind kind, std::ostream* os) { *os << ToString(kind); }

namespace {

using testing::BoxInView;

class RendererContractTest : public ::testing::TestWithParam<GlContextKind> {
 protected:
  RendererContractTest() : renderer_(GetParam(), 640, 480) {}
  Renderer renderer_;
  KinectModel kinect_{KinectParams{}};
};

TEST_P(RendererContractTest, StartsAnOpenGl33CoreContextOfTheRequestedKind) {
  EXPECT_EQ(renderer_.context_kind(), GetParam());
  EXPECT_EQ(renderer_.context_description().rfind(ToString(GetParam()) + ": ", 0), 0u)
      << renderer_.context_description();
}

TEST_P(RendererContractTest, PlaneAtKnownDistanceHasThatDepthEverywhere) {
  testing::SetUpRig(&renderer_, {BoxInView{{0, 0, 1.505}, {20, 20, 0.01}}});
  RenderRequest request;
  request.intrinsics = kinect_.depth_intrinsics();
  RenderImages images;
  renderer_.Render(request, &images);
  ASSERT_EQ(images.depth_m.size(), 640u * 480u);
  for (std::size_t i = 0; i < images.depth_m.size(); i += 97) {
    ASSERT_NEAR(images.depth_m[i], 1.5, 1e-4) << "pixel " << i;
    ASSERT_NEAR(images.cos_incidence[i], 1.0, 0.2);
    ASSERT_EQ(images.labels[i], 1);
  }
}

TEST_P(RendererContractTest, BoxProjectsWhereThePinholeModelPutsIt) {
  // A 0.4 m square at 2 m, offset 0.3 m right and 0.1 m down, in front of nothing.
  testing::SetUpRig(&renderer_, {BoxInView{{0.3, 0.1, 2.005}, {0.4, 0.4, 0.01}}});
  RenderRequest request;
  request.intrinsics = kinect_.rgb_intrinsics();
  RenderImages images;
  renderer_.Render(request, &images);
  const CameraIntrinsics& K = request.intrinsics;
  const Eigen::Vector2d top_left = K.Project({0.1, -0.1, 2.0});
  const Eigen::Vector2d bottom_right = K.Project({0.5, 0.3, 2.0});
  int u_min = 640, u_max = -1, v_min = 480, v_max = -1;
  for (int v = 0; v < 480; ++v) {
    for (int u = 0; u < 640; ++u) {
      if (images.labels[v * 640 + u] != 1) continue;
      u_min = std::min(u_min, u);
      u_max = std::max(u_max, u);
      v_min = std::min(v_min, v);
      v_max = std::max(v_max, v);
    }
  }
  EXPECT_NEAR(u_min, top_left.x(), 1.0);
  EXPECT_NEAR(v_min, top_left.y(), 1.0);
  EXPECT_NEAR(u_max, bottom_right.x(), 1.0);
  EXPECT_NEAR(v_max, bottom_right.y(), 1.0);
  // Nothing was hit around it.
  EXPECT_EQ(images.depth_m[0], 0.0f);
  EXPECT_EQ(images.labels[0], 0);
}

TEST_P(RendererContractTest, DepthOnlyViewReadsTheSameDepthFromTheZBuffer) {
  testing::SetUpRig(&renderer_, {BoxInView{{0, 0, 3.005}, {20, 20, 0.01}},
                                 BoxInView{{0.2, 0, 1.2}, {0.3, 0.3, 0.3}, 0.5}});
  RenderRequest request;
  request.intrinsics = kinect_.depth_intrinsics();
  request.color = request.labels = false;
  RenderImages shaded, depth_only;
  renderer_.Render(request, &shaded);
  request.incidence = false;
  renderer_.Render(request, &depth_only);
  ASSERT_EQ(depth_only.depth_m.size(), shaded.depth_m.size());
  EXPECT_TRUE(depth_only.cos_incidence.empty());
  std::size_t agree = 0;
  for (std::size_t i = 0; i < shaded.depth_m.size(); ++i) {
    agree += std::abs(depth_only.depth_m[i] - shaded.depth_m[i]) < 1e-4f;
  }
  EXPECT_GE(agree, shaded.depth_m.size() * 999 / 1000);
}

TEST_P(RendererContractTest, LightLevelChangesTheImage) {
  testing::SetUpRig(&renderer_, {BoxInView{{0, 0, 1.505}, {20, 20, 0.01}}});
  RenderRequest request;
  request.intrinsics = kinect_.rgb_intrinsics();
  RenderImages bright, dim;
  renderer_.Render(request, &bright);
  LightConfig light;
  light.position_m = {0.0, -0.5, 0.0};
  light.intensity = 0.1;
  renderer_.SetLights({light}, 0.02);
  renderer_.Render(request, &dim);
  const std::size_t centre = (240 * 640 + 320) * 3;
  EXPECT_GT(bright.radiance_rgb[centre], 5.0 * dim.radiance_rgb[centre]);
}

TEST_P(RendererContractTest, OpenMeshDrawnAfterACulledOneShowsItsBackFace) {
  // A culled closed box to the left, then a single square (an open mesh) to the right whose one
  // face looks away from the camera: it must be drawn from behind, whatever was drawn before it.
  const int box = renderer_.AddMesh(MakeBoxMesh({0.2f, 0.2f, 0.2f}, {0.5f, 0.5f, 0.5f}));
  Mesh square;
  square.positions = {{-0.2f, -0.2f, 0.0f}, {0.2f, -0.2f, 0.0f}, {0.2f, 0.2f, 0.0f},
                      {-0.2f, 0.2f, 0.0f}};
  // Counter-clockwise seen from +z, i.e. facing away from a camera at the origin looking down +z
  // at z = 2.
  square.indices = {0, 1, 2, 0, 2, 3};
  square.normals.assign(4, Eigen::Vector3f(0, 0, 1));
  square.uvs.assign(4, Eigen::Vector2f(0, 0));
  const int open = renderer_.AddMesh(square);
  RenderInstance culled;
  culled.mesh_id = box;
  culled.X_WO.translation() = Eigen::Vector3d(-0.4, 0, 1.5);  // nearer: drawn first
  culled.label = 1;
  culled.cull_back_faces = true;
  RenderInstance both_sides;
  both_sides.mesh_id = open;
  both_sides.X_WO.translation() = Eigen::Vector3d(0.4, 0, 2.0);
  both_sides.label = 2;
  renderer_.SetInstances({culled, both_sides});
  RenderRequest request;
  request.intrinsics = kinect_.rgb_intrinsics();
  RenderImages images;
  renderer_.Render(request, &images);
  const long box_px = std::count(images.labels.begin(), images.labels.end(), 1);
  const long square_px = std::count(images.labels.begin(), images.labels.end(), 2);
  EXPECT_GT(box_px, 1000);
  // 0.4 m at 2 m with f = 525 px: about 105 x 105 px.
  EXPECT_GT(square_px, 9000) << "the open square was culled";
}

INSTANTIATE_TEST_SUITE_P(BothContexts, RendererContractTest,
                         ::testing::Values(GlContextKind::kOsmesa, GlContextKind::kEgl),
                         [](const auto& info) { return ToString(info.param); });

TEST(GlContextKindTest, UnknownNameListsTheValidOnes) {
  try {
    ParseGlContextKind("vulkan", "--context");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "--context: unknown GL context 'vulkan' (valid: osmesa, egl)");
  }
  EXPECT_EQ(ParseGlContextKind("egl", "x"), GlContextKind::kEgl);
}

}  // namespace
}  // namespace cogrec::sim
