// The fast occlusion ranges against the exact ray test, and d = 0 behind a box.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "search/detection_model.h"
#include "search/occlusion.h"
#include "search/search_space.h"
#include "search/utility.h"

namespace cogrec::search {
namespace {

SearchSpace PaperSpace() {
  const TargetPrior target{"target", {{0, 1.0}}};
  return SearchSpace::Build(PaperRoom(), target, {});
}

double Uniform(std::mt19937& rng, double lo, double hi) {
  return lo + (hi - lo) * (rng() / 4294967296.0);
}

// Random upright boxes standing on the paper's table.
std::vector<Box3d> RandomBoxes(std::mt19937& rng, int count) {
  std::vector<Box3d> boxes;
  for (int i = 0; i < count; ++i) {
    Box3d b;
    b.size_m = {Uniform(rng, 0.04, 0.15), Uniform(rng, 0.04, 0.15), Uniform(rng, 0.05, 0.35)};
    b.center_W = {Uniform(rng, 0.85, 1.35), Uniform(rng, 1.55, 2.05), 0.73 + 0.5 * b.size_m.z()};
    b.yaw_rad = Uniform(rng, -M_PI, M_PI);
    boxes.push_back(b);
  }
  return boxes;
}

TEST(SearchOcclusionMapTest, AgreesWithExactRayTestOnRandomScenes) {
  const SearchSpace space = PaperSpace();
  std::mt19937 rng(7);
  long agree = 0, total = 0, occluded = 0;
  for (int scene = 0; scene < 10; ++scene) {
    const std::vector<Box3d> boxes = RandomBoxes(rng, 10);
    const OcclusionMap map(space, boxes);
    for (int trial = 0; trial < 20000; ++trial) {
      const int cell = static_cast<int>(rng() % space.cell_count());
      const Eigen::Vector3d p = space.CellCenter(cell);
      bool inside = false;
      for (const Box3d& b : boxes) inside = inside || b.Contains(p);
      if (inside) continue;
      const Eigen::Vector3d camera(Uniform(rng, 0.25, 1.95), Uniform(rng, 0.25, 3.35),
                                   Uniform(rng, 1.15, 1.25));
      const bool exact = IsOccludedExact(p, camera, boxes);
      agree += map.IsOccluded(cell, camera) == exact;
      occluded += exact;
      ++total;
    }
  }
  const double agreement = static_cast<double>(agree) / total;
  RecordProperty("agreement", std::to_string(agreement));
  EXPECT_GE(agreement, 0.99) << agree << " of " << total;
  // The scenes are not trivial: a fair share of the pairs is occluded.
  EXPECT_GT(static_cast<double>(occluded) / total, 0.05);
}

TEST(SearchOcclusionMapTest, OneSectorIsThePapersCoarseRangeAndAgreesLess) {
  const SearchSpace space = PaperSpace();
  std::mt19937 rng(11);
  const std::vector<Box3d> boxes = RandomBoxes(rng, 10);
  const OcclusionMap map(space, boxes, {1});
  long agree = 0, total = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    const int cell = static_cast<int>(rng() % space.cell_count());
    const Eigen::Vector3d camera(Uniform(rng, 0.25, 1.95), Uniform(rng, 0.25, 3.35), 1.2);
    agree += map.IsOccluded(cell, camera) ==
             IsOccludedExact(space.CellCenter(cell), camera, boxes);
    ++total;
  }
  // The literal corner-bounded range overestimates the hidden region near each box's silhouette.
  const double agreement = static_cast<double>(agree) / total;
  RecordProperty("agreement", std::to_string(agreement));
  EXPECT_GE(agreement, 0.85);
}

// ObjectSearch builds each map from the last one, copying the ranges of the boxes that stayed. A
// map built so must be the map built from scratch when boxes moved, went, came or changed order;
// it would not be if the copied ranges were matched to boxes by position or kept for a box that
// moved by a hair.
TEST(SearchOcclusionMapTest, AMapReusingAnEarlierOneEqualsOneBuiltFromScratch) {
  const SearchSpace space = PaperSpace();
  std::mt19937 rng(5);
  const std::vector<Box3d> before = RandomBoxes(rng, 8);
  std::vector<Box3d> after = {before[5], before[0], before[3], before[7], RandomBoxes(rng, 1)[0]};
  after[2].center_W.x() += 1e-9;  // moved
  after[3].yaw_rad += 0.3;        // turned
  const OcclusionMap earlier(space, before);
  const OcclusionMap reused(space, after, {}, &earlier);
  const OcclusionMap fresh(space, after);
  const int nz = space.cells_per_column();
  std::vector<char> hidden;
  for (int trial = 0; trial < 400; ++trial) {
    const Eigen::Vector3d camera(Uniform(rng, 0.25, 1.95), Uniform(rng, 0.25, 3.35),
                                 Uniform(rng, 0.9, 1.4));
    for (int column = 0; column < space.column_count(); column += 7) {
      ASSERT_EQ(reused.ClearHeight(column, camera), fresh.ClearHeight(column, camera));
      reused.HiddenCells(column, camera, &hidden);
      for (int k = 0; k < nz; ++k) {
        const int cell = column * nz + k;
        ASSERT_EQ(reused.IsOccluded(cell, camera), fresh.IsOccluded(cell, camera));
        // All cells of a column at once, as DetectionProbabilities asks.
        ASSERT_EQ(hidden[k] != 0, fresh.IsOccluded(cell, camera)) << "column " << column;
      }
    }
  }
}

TEST(SearchOcclusionMapTest, ClearHeightMatchesThePerCellTest) {
  const SearchSpace space = PaperSpace();
  std::mt19937 rng(3);
  const std::vector<Box3d> boxes = RandomBoxes(rng, 8);
  const OcclusionMap map(space, boxes);
  const int nz = space.cells_per_column();
  for (int trial = 0; trial < 3000; ++trial) {
    const int column = static_cast<int>(rng() % space.column_count());
    const Eigen::Vector3d camera(Uniform(rng, 0.25, 1.95), Uniform(rng, 0.25, 3.35), 1.2);
    const double clear = map.ClearHeight(column, camera);
    for (int k = 0; k < nz; ++k) {
      const int cell = column * nz + k;
      EXPECT_EQ(map.IsOccluded(cell, camera), space.CellCenter(cell).z() <= clear)
          << "column " << column << " k " << k;
    }
  }
}

TEST(SearchOcclusionMapTest, DetectionIsZeroForEveryCellBehindABox) {
  const SearchSpace space = PaperSpace();
  // A tall box in the middle of the table, the camera on its far side (+x), looking at it.
  Box3d box;
  box.center_W = {1.1, 1.8, 0.73 + 0.2};
  box.size_m = {0.1, 0.3, 0.4};
  const OcclusionMap map(space, {box});
  CameraModel camera;
  const BasePose2d base{2.0, 1.8, M_PI};
  const RigidTransform X_WC = CameraPoseInWorld(camera, base, 0.0, -20.0 * M_PI / 180.0);
  const std::vector<double> d =
      DetectionProbabilities(space, &map, DetectionModel::Constant("any", 1.0), 0, 1.0, camera,
                             X_WC);
  int behind = 0, seen = 0;
  for (int c = 0; c < space.cell_count(); ++c) {
    const Eigen::Vector3d p = space.CellCenter(c);
    // Cells inside the box are the box's (ApplyLook lowers them by its registration, it does not
    // look at them); only those behind count.
    if (box.Contains(p)) continue;
    if (IsOccludedExact(p, X_WC.translation(), {box})) {
      ++behind;
      EXPECT_EQ(d[c], 0.0) << "cell " << c;
    } else if (d[c] > 0.0) {
      ++seen;
    }
  }
  EXPECT_GT(behind, 500);
  EXPECT_GT(seen, 500);
  // In particular the low cells just behind the box (x < 1.05) at its y.
  const int low_behind = space.CellAt({1.0, 1.8, 0.75});
  ASSERT_GE(low_behind, 0);
  EXPECT_EQ(d[low_behind], 0.0);
}

}  // namespace
}  // namespace cogrec::search
