// The belief update keeps p a distribution, never raises a cell seen empty without occlusion, and
// lowers the cells of a "not the target" registration by its posterior without ruling them out.
#include <algorithm>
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
    EXPECT_GT(summary.inside_objects, 0);
    // p = look_p f / sum: the normaliser, from a cell outside every box (f = 1).
    const double scale = space.p(0) / space.look_p()[0];
    ASSERT_FALSE(registry.entries().front().box.Contains(space.CellCenter(0)));
    double sum = 0.0;
    for (int c = 0; c < space.cell_count(); ++c) {
      ASSERT_GE(space.p(c), 0.0);
      sum += space.p(c);
      const Eigen::Vector3d q = space.CellCenter(c);
      const bool inside = std::any_of(registry.entries().begin(), registry.entries().end(),
                                      [&](const auto& e) { return e.box.Contains(q); });
      // Cells inside registered boxes are not looked at (kept, as occluded ones are).
      if (!inside && d[c] > 0.0 && !IsOccludedExact(q, X_WC.translation(), boxes)) {
        EXPECT_LT(space.p(c), before[c] + 1e-15);
      }
      // Synthetic objects are "not the target" at posterior 0: their cells keep the floor's share.
      const double f = inside ? BeliefParams().not_target_floor : 1.0;
      EXPECT_GT(space.p(c), 0.0) << "cell " << c;
      EXPECT_NEAR(space.p(c), scale * f * space.look_p()[c], 1e-12 * scale) << "cell " << c;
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
  look.objects[0].candidate = true;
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

// A box on the table seen from the east, registered as "not the target" with `posterior`.
struct NotTargetLook {
  SceneObservation look;
  ObjectRegistry registry;
  std::vector<double> no_detection;  // d = 0: only the registration moves p
};

NotTargetLook LookAtBox(const SearchSpace& space, const Box3d& box, double posterior) {
  const CameraModel camera;
  const RigidTransform X_WC = CameraPoseInWorld(camera, {2.0, 1.8, M_PI}, 0.0, -25 * M_PI / 180);
  NotTargetLook out;
  out.look = SynthesizeObservation(PaperRoom(), {box}, camera, X_WC);
  for (ObservedObject& o : out.look.objects) o.target_posterior = posterior;
  out.no_detection.assign(space.cell_count(), 0.0);
  return out;
}

TEST(SearchBeliefUpdateTest, NotTheTargetLowersItsCellsByItsPosteriorButNeverToZero) {
  const SearchWorld world = PaperRoom();
  const CameraModel camera;
  Box3d box;
  box.center_W = {1.1, 1.8, 0.83};
  box.size_m = {0.1, 0.2, 0.2};
  const int inside = 0, outside = 1;
  for (const double posterior : {0.0, 1e-9, 0.3}) {
    SCOPED_TRACE("posterior " + std::to_string(posterior));
    SearchSpace space = SearchSpace::Build(world, {"t", {{0, 1.0}}}, {});
    const int cells[] = {space.CellAt({1.1, 1.8, 0.8}), space.CellAt({1.3, 1.5, 0.8})};
    ASSERT_GE(cells[inside], 0);
    ASSERT_GE(cells[outside], 0);
    NotTargetLook l = LookAtBox(space, box, posterior);
    ASSERT_EQ(l.look.objects.size(), 1u);
    l.registry.Register(l.look.objects);
    const OcclusionMap map(space, l.registry.Boxes());
    const LookSummary summary =
        ApplyLook(l.look, l.no_detection, l.registry, map, camera, &space);
    EXPECT_GT(summary.inside_objects, 0);
    EXPECT_GT(space.p(cells[inside]), 0.0);
    // Uniform before the look, and d = 0: the ratio is the registration's factor alone.
    const double expected = std::max(posterior, BeliefParams().not_target_floor);
    EXPECT_NEAR(space.p(cells[inside]) / space.p(cells[outside]), expected, 1e-9);
    // The looks' part of the belief does not hold the registration.
    EXPECT_DOUBLE_EQ(space.look_p()[cells[inside]], space.look_p()[cells[outside]]);
  }
}

TEST(SearchBeliefUpdateTest, ABoxRegisteredAgainSmallerGivesItsCellsBack) {
  // The cup glued into a cereal box's segment at one look; a later look segments the box alone
  // (its box replaces the glued one) without seeing the cup's cells.
  const SearchWorld world = PaperRoom();
  const CameraModel camera;
  SearchSpace space = SearchSpace::Build(world, {"t", {{0, 1.0}}}, {});
  Box3d glued;
  glued.center_W = {1.1, 1.82, 0.88};
  glued.size_m = {0.1, 0.24, 0.3};
  Box3d cereal = glued;
  cereal.center_W.y() = 1.86;
  cereal.size_m.y() = 0.16;
  const int cup = space.CellAt({1.1, 1.72, 0.76});
  const int free_cell = space.CellAt({1.3, 1.5, 0.76});
  ASSERT_GE(cup, 0);
  ASSERT_GE(free_cell, 0);
  ASSERT_TRUE(glued.Contains(space.CellCenter(cup)));
  ASSERT_FALSE(cereal.Contains(space.CellCenter(cup)));

  NotTargetLook first = LookAtBox(space, glued, 1e-6);
  ObjectRegistry registry;
  registry.Register(first.look.objects);
  ApplyLook(first.look, first.no_detection, registry, OcclusionMap(space, registry.Boxes()),
            camera, &space);
  const double cup_after_glued = space.p(cup);
  EXPECT_GT(cup_after_glued, 0.0);
  EXPECT_LT(cup_after_glued, 0.1 * space.p(free_cell));

  NotTargetLook second = LookAtBox(space, cereal, 1e-6);
  registry.Register(second.look.objects);
  ASSERT_EQ(registry.entries().size(), 1u);
  ApplyLook(second.look, second.no_detection, registry, OcclusionMap(space, registry.Boxes()),
            camera, &space);
  // The cup's cells are no longer under a "not the target" box: back to a free cell's share.
  EXPECT_GT(space.p(cup), 10.0 * cup_after_glued);
  EXPECT_NEAR(space.p(cup), space.p(free_cell), 1e-12);
}

TEST(SearchBeliefUpdateTest, OneLooksObjectsDoNotReplaceEachOther) {
  // A loose box (a cereal box glued to its neighbour) holds the centre of the cup beside it; both
  // are objects of the same look. A later look's box replaces the loose one.
  Box3d loose;
  loose.center_W = {1.05, 1.75, 0.87};
  loose.size_m = {0.22, 0.21, 0.28};
  Box3d cup;
  cup.center_W = {1.11, 1.80, 0.78};
  cup.size_m = {0.08, 0.05, 0.1};
  ASSERT_TRUE(loose.FootprintContains(cup.center_W.head<2>()));
  auto object = [](const Box3d& box, int id) {
    ObservedObject o;
    o.id = id;
    o.center_W = box.center_W;
    o.width_m = box.size_m.x();
    o.depth_m = box.size_m.y();
    o.height_m = box.size_m.z();
    return o;
  };
  ObjectRegistry registry;
  registry.Register({object(loose, 1), object(cup, 2)});
  EXPECT_EQ(registry.entries().size(), 2u);
  Box3d cereal = loose;
  cereal.size_m = {0.2, 0.07, 0.28};
  registry.Register({object(cereal, 1)});
  ASSERT_EQ(registry.entries().size(), 2u);
  EXPECT_EQ(registry.entries()[0].object.id, 2);
  EXPECT_DOUBLE_EQ(registry.entries()[1].box.size_m.y(), 0.07);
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
