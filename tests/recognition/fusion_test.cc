#include "recognition/fusion.h"

#include <cmath>
#include <limits>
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

TEST(FusionTest, TrackerStartsEquiprobableAndCarriesPriors) {
  CandidateTracker tracker({"A", "B", "C"});
  EXPECT_DOUBLE_EQ(tracker.initial_prior(), 1.0 / 3.0);
  const FeatureLikelihoods l = ThreeObjectsTwoFeatures();

  const std::vector<int> first = tracker.Update({{1.0, 2.0, 0.7}}, {l});
  ASSERT_EQ(first.size(), 1u);
  EXPECT_EQ(first[0], 1);
  EXPECT_NEAR(tracker.track(1).posteriors[0], 0.4, 1e-12);
  EXPECT_NEAR(tracker.track(1).posteriors[2], 0.04, 1e-12);

  // 3 cm away: the same physical candidate, so last look's posterior is this look's prior.
  const std::vector<int> second = tracker.Update({{1.03, 2.0, 0.7}}, {l});
  EXPECT_EQ(second[0], 1);
  EXPECT_NEAR(tracker.track(1).posteriors[0], 1.0 / 2.125, 1e-12);
  EXPECT_EQ(tracker.track(1).looks, 2);
  EXPECT_NEAR(tracker.track(1).p_W.x(), 1.015, 1e-12);
  EXPECT_EQ(tracker.tracks().size(), 1u);
}

TEST(FusionTest, TrackerMatchesByPosition) {
  CandidateTracker tracker({"A", "B", "C"}, {.match_radius_m = 0.05});
  const FeatureLikelihoods l = ThreeObjectsTwoFeatures();
  tracker.Update({{0.0, 0.0, 0.7}, {0.5, 0.0, 0.7}}, {l, l});
  ASSERT_EQ(tracker.tracks().size(), 2u);

  // Listed in the other order, one of them 8 cm from any track: a new candidate.
  const std::vector<int> ids = tracker.Update({{0.52, 0.01, 0.7}, {0.0, 0.08, 0.7}}, {l, l});
  EXPECT_EQ(ids[0], 2);
  EXPECT_EQ(ids[1], 3);
  EXPECT_EQ(tracker.track(1).looks, 1);
  EXPECT_EQ(tracker.track(2).looks, 2);
  EXPECT_NEAR(tracker.track(2).posteriors[0], 1.0 / 2.125, 1e-12);
  EXPECT_NEAR(tracker.track(3).posteriors[0], 0.4, 1e-12);

  // Two candidates near one track: the closer one takes it, the other starts its own.
  const std::vector<int> close = tracker.Update({{0.03, 0.0, 0.7}, {0.01, 0.0, 0.7}}, {l, l});
  EXPECT_EQ(close[1], 1);
  EXPECT_EQ(close[0], 4);
}

TEST(FusionTest, TrackerRejectsBadInput) {
  EXPECT_THROW(CandidateTracker({"A"}), InputError);
  EXPECT_THROW(CandidateTracker({"A", "B"}, {.match_radius_m = 0.0}), InputError);
  CandidateTracker tracker({"A", "B", "C"});
  EXPECT_THROW(tracker.Update({{0.0, 0.0, 0.0}}, {}), InputError);
  const FeatureLikelihoods other{{"A", "B", "D"}, {{0.5, 0.5, 0.5}}};
  EXPECT_THROW(tracker.Update({{0.0, 0.0, 0.0}}, {other}), InputError);
}

}  // namespace
}  // namespace cogrec::recognition
