// The recognizer end to end on a rendered room frame: every object is measured, and with object
// models each is classified through equation (1) and its target posterior reaches the search.
#include "recognition/recognizer.h"

#include <algorithm>
#include <cmath>

#include <limits>

#include <gtest/gtest.h>

#include "core/input_error.h"
#include "recognition/model_training.h"
#include "sim/test_bench.h"

namespace cogrec::recognition {
namespace {

class RecognizerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    sim::TestBench bench(
        sim::LoadWorldConfig(COGREC_SOURCE_DIR "/worlds/homemate_room.yaml"), {});
    const sim::RobotConfig& start = bench.world().robot;
    frame_ = new RgbdFrame(bench.Capture({start.start_x_m, start.start_y_m, start.start_yaw_rad},
                                         start.start_pan_rad, start.start_tilt_rad)
                               .frame);
  }
  static void TearDownTestSuite() { delete frame_; }
  static RgbdFrame* frame_;
};
RgbdFrame* RecognizerTest::frame_ = nullptr;

TEST_F(RecognizerTest, MeasuresEveryObjectAndReportsEachStage) {
  const RecognitionResult result =
      Recognizer().Recognize(CloudFromFrame(*frame_), frame_->X_WC, frame_->rgb_intrinsics);
  ASSERT_GE(result.objects.size(), 3u);
  for (const RecognizedObject& object : result.objects) {
    EXPECT_GT(object.features.geometric.height_m, 0.03);
    EXPECT_TRUE(object.posteriors.empty()) << "no models, no classification";
  }
  for (const char* stage : {"contexts", "octree", "segmentation", "occlusion", "features",
                            "fusion", "observation"}) {
    bool found = false;
    for (const StageTiming& t : result.timings) found |= t.stage == stage;
    EXPECT_TRUE(found) << stage;
  }
}

TEST_F(RecognizerTest, ClassifiesWithModelsAndSharesTheTargetPosterior) {
  const OrganizedCloud cloud = CloudFromFrame(*frame_);
  const RecognitionResult measured = Recognizer().Recognize(cloud, frame_->X_WC, frame_->rgb_intrinsics);
  ASSERT_GE(measured.objects.size(), 2u);
  // Models learnt from this very look of objects 1 and 2: each must then be recognised as itself.
  ObjectModelSet models;
  models.objects.push_back(FitObjectModel(
      "first", std::vector<CandidateFeatures>{measured.objects[0].features}));
  models.objects.push_back(FitObjectModel(
      "second", std::vector<CandidateFeatures>{measured.objects[1].features}));
  // Classification alone: with two models every segment matches one of them, and the part merge
  // (tested in tests/training/part_merge_test.cc) may join two that border each other.
  RecognizerParams params;
  params.merge_parts_of_one_object = false;
  const RecognitionResult result =
      Recognizer(params, models, "first").Recognize(cloud, frame_->X_WC, frame_->rgb_intrinsics);
  ASSERT_EQ(result.objects.size(), measured.objects.size());
  for (int k = 0; k < 2; ++k) {
    const RecognizedObject& object = result.objects[k];
    ASSERT_EQ(object.posteriors.size(), 2u);
    EXPECT_EQ(object.best_model, k);
    EXPECT_GT(object.posteriors[k], 0.5);
    EXPECT_EQ(result.observation.objects[k].best_match, k == 0 ? "first" : "second");
    EXPECT_DOUBLE_EQ(result.observation.objects[k].target_posterior, object.posteriors[0]);
    // Occlusion pulls likelihoods toward 0.5, never past it.
    for (const auto& row : object.likelihoods.per_feature) {
      for (double l : row) {
        EXPECT_GE(l, 0.0);
        EXPECT_LE(l, 1.0);
      }
    }
  }
}

TEST_F(RecognizerTest, AnalyseJoinedMeasuresTwoSegmentsAsOne) {
  const OrganizedCloud cloud = CloudFromFrame(*frame_);
  const Recognizer recognizer;
  const RecognitionResult result = recognizer.Recognize(cloud, frame_->X_WC, frame_->rgb_intrinsics);
  ASSERT_GE(result.objects.size(), 2u);
  ASSERT_EQ(result.objects[0].context_index, result.objects[1].context_index);
  const RecognizedObject one =
      recognizer.AnalyseJoined(cloud, frame_->rgb_intrinsics, result, {1});
  // One part alone is measured as Recognize measured it.
  EXPECT_EQ(one.features.geometric.AsArray(), result.objects[0].features.geometric.AsArray());
  const RecognizedObject both =
      recognizer.AnalyseJoined(cloud, frame_->rgb_intrinsics, result, {2, 1});
  EXPECT_EQ(both.id, 1);
  EXPECT_EQ(both.segment_index, result.objects[0].segment_index);
  // The union's median range lies between its parts'.
  const double near = std::min(result.objects[0].environment.distance_m,
                               result.objects[1].environment.distance_m);
  const double far = std::max(result.objects[0].environment.distance_m,
                              result.objects[1].environment.distance_m);
  EXPECT_GE(both.environment.distance_m, near);
  EXPECT_LE(both.environment.distance_m, far);
  EXPECT_THROW(recognizer.AnalyseJoined(cloud, frame_->rgb_intrinsics, result, {}), InputError);
  EXPECT_THROW(recognizer.AnalyseJoined(cloud, frame_->rgb_intrinsics, result,
                                        {static_cast<int>(result.objects.size()) + 1}),
               InputError);
}

TEST_F(RecognizerTest, ATargetWithoutAModelIsAnInputError) {
  ObjectModelSet models;
  for (const char* name : {"a", "b"}) {
    ObjectModel model;
    model.name = std::string(name);
    models.objects.push_back(std::move(model));
  }
  EXPECT_THROW(Recognizer({}, models, "yellow_cup"), InputError);
  EXPECT_THROW(Recognizer({}, std::nullopt, "yellow_cup"), InputError);
}

TEST(RecognizerParamsTest, NamesTheCutSettingItRejects) {
  const auto error_of = [](const RecognizerParams& params) {
    std::string error;
    EXPECT_FALSE(params.IsValid(&error));
    return error;
  };
  RecognizerParams params;
  std::string error;
  EXPECT_TRUE(params.IsValid(&error)) << error;
  params.split_evidence_gain = -1.0;
  EXPECT_EQ(error_of(params), "split_evidence_gain: must be at least 0");
  params = {};
  params.split_min_part_evidence = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(error_of(params), "split_min_part_evidence: must be finite");
  params = {};
  params.split_min_side_part_evidence = -std::numeric_limits<double>::infinity();
  EXPECT_EQ(error_of(params), "split_min_side_part_evidence: must be finite");
  params = {};
  params.split_side_step_m = 0.0;
  EXPECT_EQ(error_of(params), "split_side_step_m: must be a positive length");
  params = {};
  params.split_min_side_shape_evidence = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(error_of(params), "split_min_side_shape_evidence: must be a number");
  params = {};
  params.split_screened_cuts = 0;
  EXPECT_EQ(error_of(params), "split_screened_cuts: must be at least 1");
  params = {};
  params.split_min_upper_part_height_m = -0.01;
  EXPECT_EQ(error_of(params), "split_min_upper_part_height_m: must be a length of at least 0");
  params = {};
  params.split_min_part_points = 0;
  EXPECT_EQ(error_of(params), "split_min_part_points: must be at least 1");
  EXPECT_THROW(Recognizer(params, std::nullopt), InputError);
}

}  // namespace
}  // namespace cogrec::recognition
