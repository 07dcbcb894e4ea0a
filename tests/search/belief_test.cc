// The belief update keeps p a distribution and never raises a cell seen empty without occlusion.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "search/object_search.h"
#include "search/utility.h"

namespace cogrec::search {
namespace {

TEST(SearchBeliefUpdateTest, StaysADistributionAndNeverRaisesSeenEmptyCells) {
  const SearchWorld world = PaperRoom();
  const CameraModel camera;
  SearchSpace space = SearchSpace::Build(world, {"t", {{0, 1.0}}}, {});
  std::mt19937 rng(5);
  std::vector<Box3d> boxes;
  for (int i = 0; i < 6; ++i) {
    Box3d b;
    b.size_m = {0.08, 0.08, 0.1 + 0.04 * i};
    b.center_W = {0.9 + 0.08 * i, 1.6 + 0.07 * (i % 3), 0.73 + 0.5 * b.size_m.z()};
    boxes.push_back(b);
  }
  ObjectRegistry registry;
  const DetectionModel detection = DetectionModel::Constant("any", 0.8);
  const BasePose2d poses[] = {{0.4, 0.4, 0.9}, {1.9, 3.2, -2.0}, {0.3, 2.6, -0.6},
                              {1.9, 0.6, 2.3}};
  for (const BasePose2d& base : poses) {
    double pan = 0.0, tilt = 0.0;
    AimAt(camera, base, {1.1, 1.8, 0.8}, &pan, &tilt);
    const RigidTransform X_WC = CameraPoseInWorld(camera, base, pan, tilt);
    const SceneObservation look = SynthesizeObservation(world, boxes, camera, X_WC);
    registry.Register(look.objects);
    const OcclusionMap map(space, registry.Boxes());
    const std::vector<double> d =
        DetectionProbabilities(space, &map, detection, 0, 1.0, camera, X_WC);
    const std::vector<double> before = space.p();
    const LookSummary summary = ApplyLook(look, d, registry, map, camera, &space);
    EXPECT_GT(summary.seen_empty, 0);
    double sum = 0.0;
    for (int c = 0; c < space.cell_count(); ++c) {
      ASSERT_GE(space.p(c), 0.0);
      sum += space.p(c);
      const Eigen::Vector3d q = space.CellCenter(c);
      if (d[c] > 0.0 && !IsOccludedExact(q, X_WC.translation(), boxes)) {
        EXPECT_LT(space.p(c), before[c] + 1e-15);
      }
      for (const auto& e : registry.entries()) {
        if (e.box.Contains(q)) {
          EXPECT_EQ(space.p(c), 0.0);
        }
      }
    }
    EXPECT_NEAR(sum, 1.0, 1e-9);
  }
}

TEST(SearchBeliefUpdateTest, CandidatePosteriorIsFoldedIn) {
  const SearchWorld world = PaperRoom();
  const CameraModel camera;
  SearchSpace space = SearchSpace::Build(world, {"t", {{0, 1.0}}}, {});
  const RigidTransform X_WC = CameraPoseInWorld(camera, {2.0, 1.8, M_PI}, 0.0, -25 * M_PI / 180);
  Box3d box;
  box.center_W = {1.1, 1.8, 0.78};
  box.size_m = {0.1, 0.1, 0.1};
  SceneObservation look = SynthesizeObservation(world, {box}, camera, X_WC);
  ASSERT_EQ(look.objects.size(), 1u);
  look.objects[0].target_posterior = 0.6;
  ObjectRegistry registry;
  registry.Register(look.objects);
  const OcclusionMap map(space, registry.Boxes());
  const std::vector<double> d =
      DetectionProbabilities(space, &map, DetectionModel::Constant("any", 0.9), 0, 1.0, camera, X_WC);
  const LookSummary summary = ApplyLook(look, d, registry, map, camera, &space);
  EXPECT_EQ(summary.best_candidate, 0);
  double inside = 0.0;
  for (int c = 0; c < space.cell_count(); ++c) {
    if (box.Contains(space.CellCenter(c))) inside += space.p(c);
  }
  EXPECT_NEAR(inside, 0.6, 1e-9);
}

TEST(SearchBeliefUpdateTest, CellsBehindAnUnregisteredBlockerKeepTheirShare) {
  // A look whose seen surface misses a patch (something unregistered hides it): cells whose line
  // of sight ends on that patch are occluded and keep p; the rest lose it.
  const SearchWorld world = PaperRoom();
  const CameraModel camera;
  SearchSpace space = SearchSpace::Build(world, {"t", {{0, 1.0}}}, {});
  const RigidTransform X_WC = CameraPoseInWorld(camera, {2.0, 1.8, M_PI}, 0.0, -25 * M_PI / 180);
  SceneObservation look = SynthesizeObservation(world, {}, camera, X_WC);
  auto& seen = look.contexts[0].seen_surface_xy_W;
  std::erase_if(seen, [](const Eigen::Vector2d& p) {
    return (p - Eigen::Vector2d(1.0, 1.8)).cwiseAbs().maxCoeff() < 0.08;
  });
  const OcclusionMap map(space, {});
  const std::vector<double> d =
      DetectionProbabilities(space, &map, DetectionModel::Constant("any", 0.9), 0, 1.0, camera, X_WC);
  ObjectRegistry registry;
  const LookSummary summary = ApplyLook(look, d, registry, map, camera, &space);
  EXPECT_GT(summary.occluded, 0);
  const int patch = space.CellAt({1.0, 1.8, 0.74});
  const int open = space.CellAt({1.3, 1.6, 0.74});
  ASSERT_GE(patch, 0);
  ASSERT_GE(open, 0);
  EXPECT_GT(space.p(patch), 5.0 * space.p(open));
}

}  // namespace
}  // namespace cogrec::search
