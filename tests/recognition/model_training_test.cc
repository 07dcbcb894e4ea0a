// Learning an object's likelihood models from its training views, and telling two objects apart
// with them through equation (1).
#include "recognition/model_training.h"

#include <algorithm>

#include <gtest/gtest.h>

#include "core/input_error.h"
#include "recognition/fusion.h"

namespace cogrec::recognition {
namespace {

CandidateFeatures Sample(double height_m, double top_width_m, double hue_rad, int descriptors,
                         float descriptor_value) {
  CandidateFeatures sample;
  sample.geometric.height_m = height_m;
  sample.geometric.top_width_m = top_width_m;
  sample.geometric.top_length_m = top_width_m;
  sample.geometric.middle_width_m = top_width_m;
  sample.geometric.top_area_m2 = top_width_m * top_width_m;
  sample.geometric.volume_m3 = top_width_m * top_width_m * height_m;
  ColourCluster cluster;
  cluster.mean_hue_rad = hue_rad;
  cluster.mean_saturation = 0.8;
  cluster.pixel_fraction = 1.0;
  cluster.scattering_index = 1.0;
  cluster.photometric_ratio = 0.5;
  sample.colour = {cluster};
  for (int d = 0; d < descriptors; ++d) sample.sift.keypoints_uv.emplace_back(d, 0.0f);
  sample.sift.descriptors = SiftDescriptors::Constant(descriptors, 128, descriptor_value);
  for (int d = 0; d < descriptors; ++d) sample.sift.descriptors(d, d % 128) += 50.0f;
  return sample;
}

TEST(ModelTraining, GaussiansAreTheSampleMeanAndSigma) {
  const std::vector<CandidateFeatures> samples = {Sample(0.10, 0.06, 1.0, 3, 1.0f),
                                                  Sample(0.12, 0.06, 1.0, 3, 1.0f),
                                                  Sample(0.14, 0.06, 1.0, 3, 1.0f)};
  const ObjectModel model = FitObjectModel("box", samples);
  EXPECT_EQ(model.name, "box");
  EXPECT_NEAR(model.geometric[0].mean, 0.12, 1e-12);
  EXPECT_NEAR(model.geometric[0].sigma, 0.02, 1e-12);  // sample sigma of 0.10, 0.12, 0.14
  // All views agree on the width: the sigma is the floor, not zero.
  EXPECT_NEAR(model.geometric[3].mean, 0.06, 1e-12);
  EXPECT_DOUBLE_EQ(model.geometric[3].sigma, ModelTrainingParams{}.min_geometric_sigma[3]);
}

TEST(ModelTraining, FirstColourExemplarIsTheMedoidView) {
  // Two views agree on hue 1.0, one outlier says 2.5: the first exemplar is a hue-1.0 view.
  const std::vector<CandidateFeatures> samples = {Sample(0.1, 0.06, 2.5, 1, 0.0f),
                                                  Sample(0.1, 0.06, 1.0, 1, 0.0f),
                                                  Sample(0.1, 0.06, 1.05, 1, 0.0f)};
  ModelTrainingParams one;
  one.max_colour_views = 1;
  const ObjectModel model = FitObjectModel("cup", samples, one);
  ASSERT_EQ(model.colour.views.size(), 1u);
  ASSERT_EQ(model.colour.views[0].size(), 1u);
  EXPECT_NEAR(model.colour.views[0][0].mean_hue_rad, 1.0, 0.06);
}

TEST(ModelTraining, SidesOfDifferentColourGetAnExemplarEach) {
  // Two sides: hue 1.0 (seen twice, once a little off) and hue 2.5 (seen twice). One exemplar a
  // side; the near-duplicate view adds less than min_colour_view_gain and is not kept.
  const std::vector<CandidateFeatures> samples = {
      Sample(0.1, 0.06, 1.0, 1, 0.0f), Sample(0.1, 0.06, 1.02, 1, 0.0f),
      Sample(0.1, 0.06, 2.5, 1, 0.0f), Sample(0.1, 0.06, 2.5, 1, 0.0f)};
  const ObjectModel model = FitObjectModel("box", samples);
  ASSERT_EQ(model.colour.views.size(), 2u);
  std::vector<double> hues;
  for (const auto& view : model.colour.views) hues.push_back(view.at(0).mean_hue_rad);
  std::sort(hues.begin(), hues.end());
  EXPECT_NEAR(hues[0], 1.0, 0.03);
  EXPECT_NEAR(hues[1], 2.5, 1e-9);
  // Each side is then explained by its own exemplar.
  EXPECT_GT(model.colour.Likelihood(samples[0].colour), 0.99);
  EXPECT_GT(model.colour.Likelihood(samples[2].colour), 0.99);
}

TEST(ModelTraining, SiftBankIsThinnedEvenlyOverTheViews) {
  ModelTrainingParams params;
  params.max_sift_descriptors = 10;
  const std::vector<CandidateFeatures> samples = {Sample(0.1, 0.06, 1.0, 20, 1.0f),
                                                  Sample(0.1, 0.06, 1.0, 20, 2.0f)};
  const ObjectModel model = FitObjectModel("can", samples, params);
  ASSERT_EQ(model.sift.bank.rows(), 10);
  int from_first = 0;
  for (int r = 0; r < model.sift.bank.rows(); ++r) from_first += model.sift.bank(r, 127) < 1.5f;
  EXPECT_EQ(from_first, 5) << "half the bank from each view";
}

TEST(ModelTraining, NoViewIsAnInputError) {
  EXPECT_THROW(FitObjectModel("ghost", {}), InputError);
}

// One model per object, fitted on its samples, in order.
ObjectModelSet FitSet(const std::vector<std::string>& names,
                      const std::vector<std::vector<CandidateFeatures>>& samples) {
  ObjectModelSet set;
  for (std::size_t i = 0; i < names.size(); ++i) {
    set.objects.push_back(FitObjectModel(names[i], samples[i]));
  }
  return set;
}

TEST(ModelTraining, FittedModelsTellTheirObjectsApartThroughEquationOne) {
  const std::vector<std::vector<CandidateFeatures>> samples = {
      {Sample(0.20, 0.06, 0.1, 4, 1.0f), Sample(0.21, 0.06, 0.1, 4, 1.0f)},
      {Sample(0.08, 0.10, 4.0, 4, 9.0f), Sample(0.09, 0.10, 4.0, 4, 9.0f)}};
  ObjectModelSet set = FitSet({"tall_red", "short_blue"}, samples);
  const std::vector<std::vector<int>> poses = {{0, 1}, {0, 1}};
  FitSiftVoteRates(samples, poses, {}, &set);
  const FeatureLikelihoods likelihoods = Likelihoods(set, Sample(0.205, 0.06, 0.12, 4, 1.0f));
  EXPECT_GT(likelihoods.per_feature[kSiftFeatureRow][0], 0.99);
  EXPECT_EQ(likelihoods.per_feature[kSiftFeatureRow][1], kLikelihoodFloor);
  EXPECT_GT(Posterior(0, likelihoods, 0.5), 0.9);
  EXPECT_LT(Posterior(1, likelihoods, 0.5), 0.1);
}

// Vote rates: each view's descriptors are matched with the banks of the other poses, so that a
// view never votes for itself through its own descriptors; one pseudo-vote per outcome.
TEST(ModelTraining, VoteRatesLeaveEachViewsOwnPoseOut) {
  // Two views of each object with the same descriptors, and distinct descriptors per object.
  const std::vector<std::vector<CandidateFeatures>> samples = {
      {Sample(0.20, 0.06, 0.1, 4, 1.0f), Sample(0.20, 0.06, 0.1, 4, 1.0f)},
      {Sample(0.08, 0.10, 4.0, 4, 9.0f), Sample(0.08, 0.10, 4.0, 4, 9.0f)}};
  ObjectModelSet set = FitSet({"a", "b"}, samples);
  // Two poses: each view finds its twin in the other pose and votes for its own object.
  const std::vector<std::vector<int>> two_poses = {{0, 1}, {0, 1}};
  FitSiftVoteRates(samples, two_poses, {}, &set);
  // 8 descriptors + 3 pseudo-votes: 9 / 11 for itself, 1 / 11 each for the rest.
  ASSERT_EQ(set.objects[0].sift.vote_rates.size(), 3u);
  EXPECT_DOUBLE_EQ(set.objects[0].sift.vote_rates[0], 9.0 / 11.0);
  EXPECT_DOUBLE_EQ(set.objects[0].sift.vote_rates[1], 1.0 / 11.0);
  EXPECT_DOUBLE_EQ(set.objects[1].sift.vote_rates[1], 9.0 / 11.0);
  // One pose (the same base position under two lights): the own bank is left out whole, so the
  // descriptors find their nearest neighbours in the other object's bank and vote for it.
  const std::vector<std::vector<int>> one_pose = {{3, 3}, {0, 1}};
  FitSiftVoteRates(samples, one_pose, {}, &set);
  EXPECT_DOUBLE_EQ(set.objects[0].sift.vote_rates[0], 1.0 / 11.0);
  EXPECT_DOUBLE_EQ(set.objects[0].sift.vote_rates[1], 9.0 / 11.0);
  EXPECT_DOUBLE_EQ(set.objects[1].sift.vote_rates[1], 9.0 / 11.0);
  std::string error;
  EXPECT_TRUE(set.IsValid(&error)) << error;
}

}  // namespace
}  // namespace cogrec::recognition
