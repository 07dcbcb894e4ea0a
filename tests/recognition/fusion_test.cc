#include "recognition/fusion.h"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/input_error.h"

namespace cogrec::recognition {
namespace {

// Three objects, two features:
//   feature 1: P(M1|A) = 0.8, P(M1|B) = 0.4, P(M1|C) = 0.2
//   feature 2: P(M2|A) = 0.6, P(M2|B) = 0.9, P(M2|C) = 0.3
FeatureLikelihoods ThreeObjectsTwoFeatures() {
  return {{"A", "B", "C"}, {{0.8, 0.4, 0.2}, {0.6, 0.9, 0.3}}};
}

TEST(FusionTest, EquationOneOnHandComputedNumbers) {
  const FeatureLikelihoods l = ThreeObjectsTwoFeatures();
  const double prior = 1.0 / 3.0;
  // A: pos = 0.8 * 0.6 = 0.48, neg = max(0.4, 0.2) * max(0.9, 0.3) = 0.36,
  //    P = 1 / (1 + 0.36 * (2/3) / (0.48 * (1/3))) = 1 / (1 + 0.24 / 0.16) = 0.4
  EXPECT_NEAR(Posterior(0, l, prior), 0.4, 1e-12);
  // B: pos = 0.4 * 0.9 = 0.36, neg = 0.8 * 0.6 = 0.48,
  //    P = 1 / (1 + 0.32 / 0.12) = 3 / 11
  EXPECT_NEAR(Posterior(1, l, prior), 3.0 / 11.0, 1e-12);
  // C: pos = 0.2 * 0.3 = 0.06, neg = 0.8 * 0.9 = 0.72, P = 1 / (1 + 0.48 / 0.02) = 1 / 25
  EXPECT_NEAR(Posterior(2, l, prior), 0.04, 1e-12);
  // A again with the carried prior 0.4: P = 1 / (1 + 0.36 * 0.6 / (0.48 * 0.4)) = 1 / 2.125
  EXPECT_NEAR(Posterior(0, l, 0.4), 1.0 / 2.125, 1e-12);

  const std::vector<double> all = Posteriors(l, {prior, prior, prior});
  ASSERT_EQ(all.size(), 3u);
  EXPECT_NEAR(all[1], 3.0 / 11.0, 1e-12);
}

TEST(FusionTest, EvidenceLogRatioGivesThePosteriorWithAnyPrior) {
  const FeatureLikelihoods l = ThreeObjectsTwoFeatures();
  // A: log(0.48 / 0.36); with the prior's logit the posterior 0.4 again.
  EXPECT_NEAR(EvidenceLogRatio(0, l), std::log(0.48 / 0.36), 1e-12);
  const double logit = std::log((1.0 / 3.0) / (2.0 / 3.0));
  EXPECT_NEAR(1.0 / (1.0 + std::exp(-(EvidenceLogRatio(0, l) + logit))), 0.4, 1e-12);
  // Where both posteriors round to 1, the evidence still tells them apart.
  const FeatureLikelihoods sure{{"A", "B"}, std::vector<std::vector<double>>(40, {0.9, 1e-4})};
  const FeatureLikelihoods surer{{"A", "B"}, std::vector<std::vector<double>>(41, {0.9, 1e-4})};
  EXPECT_EQ(Posterior(0, sure, 0.5), Posterior(0, surer, 0.5));
  EXPECT_GT(EvidenceLogRatio(0, surer), EvidenceLogRatio(0, sure));
  EXPECT_EQ(EvidenceLogRatio(0, FeatureLikelihoods{{"A", "B"}, {{0.0, 0.7}}}),
            -std::numeric_limits<double>::infinity());
  EXPECT_THROW(EvidenceLogRatio(2, FeatureLikelihoods{{"A", "B"}, {{0.5, 0.5}}}), InputError);
}

TEST(FusionTest, ZeroLikelihoodAndEqualEvidence) {
  const FeatureLikelihoods zero{{"A", "B"}, {{0.0, 0.7}}};
  EXPECT_EQ(Posterior(0, zero, 0.5), 0.0);
  EXPECT_EQ(Posterior(1, zero, 0.5), 1.0);
  // Equal evidence leaves the prior unchanged.
  const FeatureLikelihoods equal{{"A", "B"}, {{0.3, 0.3}, {0.9, 0.9}}};
  EXPECT_NEAR(Posterior(0, equal, 0.2), 0.2, 1e-12);
  // No features: the posterior is the prior.
  EXPECT_NEAR(Posterior(1, FeatureLikelihoods{{"A", "B"}, {}}, 0.3), 0.3, 1e-12);
}

TEST(FusionTest, RejectsBadInput) {
  const FeatureLikelihoods l = ThreeObjectsTwoFeatures();
  EXPECT_THROW(Posterior(3, l, 0.5), InputError);
  EXPECT_THROW(Posterior(0, l, 1.5), InputError);
  EXPECT_THROW(Posterior(0, FeatureLikelihoods{{"A"}, {{0.5}}}, 0.5), InputError);
  EXPECT_THROW(Posterior(0, FeatureLikelihoods{{"A", "B"}, {{0.5}}}, 0.5), InputError);
  EXPECT_THROW(Posterior(0, FeatureLikelihoods{{"A", "B"}, {{0.5, 1.2}}}, 0.5), InputError);
  EXPECT_THROW(Posteriors(l, {0.5}), InputError);
}

TEST(FusionTest, ScaleTowardHalfEndpoints) {
  EXPECT_DOUBLE_EQ(ScaleTowardHalf(0.9, 1.0), 0.9);
  EXPECT_DOUBLE_EQ(ScaleTowardHalf(0.9, 0.0), 0.5);
  EXPECT_DOUBLE_EQ(ScaleTowardHalf(0.1, 0.0), 0.5);
  EXPECT_DOUBLE_EQ(ScaleTowardHalf(0.9, 0.5), 0.7);
  EXPECT_DOUBLE_EQ(ScaleTowardHalf(0.1, 0.5), 0.3);
  EXPECT_THROW(ScaleTowardHalf(0.5, 1.1), InputError);
  EXPECT_THROW(ScaleTowardHalf(0.5, -0.1), InputError);
}

// An upright box on the 0.73 m table: centre (x, y), size w x d x h [m], turned by yaw [rad].
ObservedObject BoxAt(double x, double y, double w, double d, double h = 0.1, double yaw = 0.0) {
  ObservedObject o;
  o.center_W = {x, y, 0.73 + 0.5 * h};
  o.width_m = w;
  o.depth_m = d;
  o.height_m = h;
  o.yaw_rad = yaw;
  return o;
}

TEST(FusionTest, BoxOverlapOfTurnedAndStackedBoxes) {
  const ObservedObject a = BoxAt(1.0, 2.0, 0.1, 0.1);
  EXPECT_NEAR(BoxOverlapM3(a, a), 1e-3, 1e-15);
  // A square and the same square turned 45 deg share a regular octagon, 2 (sqrt 2 - 1) of it.
  EXPECT_NEAR(BoxOverlapM3(a, BoxAt(1.0, 2.0, 0.1, 0.1, 0.1, M_PI / 4)),
              2.0 * (std::sqrt(2.0) - 1.0) * 1e-3, 1e-12);
  EXPECT_NEAR(BoxOverlapM3(a, BoxAt(1.05, 2.0, 0.1, 0.1)), 0.5e-3, 1e-15);
  EXPECT_EQ(BoxOverlapM3(a, BoxAt(1.2, 2.0, 0.1, 0.1)), 0.0);
  // Stacked 1 mm above it: the footprints coincide, the heights do not meet.
  ObservedObject above = a;
  above.center_W.z() += 0.101;
  EXPECT_EQ(BoxOverlapM3(a, above), 0.0);
}

TEST(FusionTest, TrackerStartsEquiprobableAndCarriesPriors) {
  CandidateTracker tracker({"A", "B", "C"});
  EXPECT_DOUBLE_EQ(tracker.initial_prior(), 1.0 / 3.0);
  const FeatureLikelihoods l = ThreeObjectsTwoFeatures();

  const std::vector<int> first = tracker.Update({BoxAt(1.0, 2.0, 0.08, 0.08)}, {l});
  ASSERT_EQ(first.size(), 1u);
  EXPECT_EQ(first[0], 1);
  EXPECT_NEAR(tracker.track(1).posteriors[0], 0.4, 1e-12);
  EXPECT_NEAR(tracker.track(1).posteriors[2], 0.04, 1e-12);

  // 1 cm away and a little shallower (another view): the same physical candidate, so last
  // look's posterior is this look's prior.
  const std::vector<int> second = tracker.Update({BoxAt(1.01, 2.0, 0.08, 0.06)}, {l});
  EXPECT_EQ(second[0], 1);
  EXPECT_NEAR(tracker.track(1).posteriors[0], 1.0 / 2.125, 1e-12);
  EXPECT_EQ(tracker.track(1).looks, 2);
  EXPECT_NEAR(tracker.track(1).object.center_W.x(), 1.01, 1e-12);
  EXPECT_EQ(tracker.tracks().size(), 1u);
}

TEST(FusionTest, TrackerMatchesByOverlap) {
  CandidateTracker tracker({"A", "B", "C"});
  const FeatureLikelihoods l = ThreeObjectsTwoFeatures();
  tracker.Update({BoxAt(0.0, 0.0, 0.08, 0.08), BoxAt(0.5, 0.0, 0.08, 0.08)}, {l, l});
  ASSERT_EQ(tracker.tracks().size(), 2u);

  // Listed in the other order, one of them moved by its own width: a new candidate.
  const std::vector<int> ids =
      tracker.Update({BoxAt(0.51, 0.01, 0.08, 0.08), BoxAt(0.0, 0.08, 0.08, 0.08)}, {l, l});
  EXPECT_EQ(ids[0], 2);
  EXPECT_EQ(ids[1], 3);
  EXPECT_EQ(tracker.track(1).looks, 1);
  EXPECT_EQ(tracker.track(2).looks, 2);
  EXPECT_NEAR(tracker.track(2).posteriors[0], 1.0 / 2.125, 1e-12);
  EXPECT_NEAR(tracker.track(3).posteriors[0], 0.4, 1e-12);
}

TEST(FusionTest, TrackerMatchesAnObjectSeenFromTheOtherSide) {
  // Each view fits its box to the half of a cup it sees: 4 cm deep, 3 cm apart, turned.
  CandidateTracker tracker({"A", "B", "C"});
  const FeatureLikelihoods l = ThreeObjectsTwoFeatures();
  tracker.Update({BoxAt(0.0, -0.015, 0.08, 0.04)}, {l});
  const std::vector<int> ids = tracker.Update({BoxAt(0.0, 0.015, 0.08, 0.04, 0.1, 0.2)}, {l});
  EXPECT_EQ(ids[0], 1);
  EXPECT_NEAR(tracker.track(1).posteriors[0], 1.0 / 2.125, 1e-12);
}

TEST(FusionTest, TrackerSplitKeepsTheTrackForThePieceMostLikeIt) {
  CandidateTracker tracker({"A", "B", "C"});
  const FeatureLikelihoods l = ThreeObjectsTwoFeatures();
  tracker.Update({BoxAt(0.0, 0.0, 0.08, 0.08)}, {l});
  // The object split in two: 5 cm of its depth and the other 3 cm (under 1 / max_volume_ratio
  // of it: a fragment).
  const std::vector<int> ids =
      tracker.Update({BoxAt(0.0, -0.025, 0.08, 0.03), BoxAt(0.0, 0.015, 0.08, 0.05)}, {l, l});
  EXPECT_EQ(ids[1], 1);
  EXPECT_EQ(ids[0], 2);
  EXPECT_NEAR(tracker.track(1).posteriors[0], 1.0 / 2.125, 1e-12);
  EXPECT_NEAR(tracker.track(2).posteriors[0], 0.4, 1e-12);
}

// Eleven catalogue objects, as the bench has; the target is the first.
std::vector<std::string> ElevenObjects() {
  std::vector<std::string> names = {"yellow_cup"};
  for (int i = 1; i < 11; ++i) names.push_back("object_" + std::to_string(i));
  return names;
}

// One feature row: the target's likelihood `target`, every other object's `rival`.
FeatureLikelihoods OneRow(double target, double rival) {
  std::vector<double> row(11, rival);
  row[0] = target;
  return {ElevenObjects(), {row}};
}

TEST(FusionTest, AFragmentsPosteriorIsNotTheWholeCupsPrior) {
  // Issue 12: a fragment of the cup (a 2 cm strip of its near side, its centre 3 cm from the
  // cup's) driven to the clamped prior, then the whole cup with likelihoods that alone give 0.94.
  CandidateTracker tracker(ElevenObjects());
  const ObservedObject fragment = BoxAt(1.1, 1.77, 0.08, 0.02);
  const ObservedObject cup = BoxAt(1.1, 1.8, 0.08, 0.08);
  for (int look = 0; look < 2; ++look) tracker.Update({fragment}, {OneRow(0.001, 0.5)});
  ASSERT_LT(tracker.track(1).posteriors[0], 2e-4);
  // 1 / (1 + 10 * rival / target) = 0.94 with the equiprobable prior 1/11.
  const FeatureLikelihoods whole = OneRow(1.0, (1.0 / 0.94 - 1.0) / 10.0);
  ASSERT_NEAR(Posterior(0, whole, 1.0 / 11.0), 0.94, 1e-9);
  const std::vector<int> ids = tracker.Update({cup}, {whole});
  EXPECT_EQ(ids[0], 2);
  EXPECT_GE(tracker.track(2).posteriors[0], 0.9);
  EXPECT_NEAR(tracker.track(2).posteriors[0], 0.94, 1e-9);
  EXPECT_EQ(tracker.track(1).looks, 2);
}

TEST(FusionTest, AMergeOfTwoTracksStartsFromTheEquiprobablePrior) {
  // The cup (driven low by bad looks) and a box beside it, then one segment holding both.
  CandidateTracker tracker(ElevenObjects());
  const FeatureLikelihoods low = OneRow(0.001, 0.5);
  for (int look = 0; look < 2; ++look) {
    tracker.Update({BoxAt(1.1, 1.8, 0.08, 0.08), BoxAt(1.1, 1.9, 0.08, 0.1)}, {low, low});
  }
  const FeatureLikelihoods merged = OneRow(0.6, 0.5);
  const std::vector<int> ids = tracker.Update({BoxAt(1.1, 1.85, 0.08, 0.18)}, {merged});
  EXPECT_EQ(ids[0], 3);
  EXPECT_NEAR(tracker.track(3).posteriors[0], Posterior(0, merged, 1.0 / 11.0), 1e-12);
}

TEST(FusionTest, TrackerRejectsBadInput) {
  EXPECT_THROW(CandidateTracker({"A"}), InputError);
  EXPECT_THROW(CandidateTracker({"A", "B"}, {.min_overlap = 0.0}), InputError);
  EXPECT_THROW(CandidateTracker({"A", "B"}, {.max_volume_ratio = 0.5}), InputError);
  EXPECT_THROW(CandidateTracker({"A", "B"}, {.merge_min_overlap = 1.5}), InputError);
  CandidateTracker tracker({"A", "B", "C"});
  const ObservedObject box = BoxAt(0.0, 0.0, 0.1, 0.1);
  EXPECT_THROW(tracker.Update({box}, {}), InputError);
  const FeatureLikelihoods other{{"A", "B", "D"}, {{0.5, 0.5, 0.5}}};
  EXPECT_THROW(tracker.Update({box}, {other}), InputError);
  EXPECT_THROW(tracker.Update({BoxAt(0.0, 0.0, 0.1, 0.0)}, {ThreeObjectsTwoFeatures()}),
               InputError);
}

}  // namespace
}  // namespace cogrec::recognition
