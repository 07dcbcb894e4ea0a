// Object models learned on the test bench (recognition issue, item 5): every catalogue object
// alone on the table is recognised at held-out viewpoints, and the geometric features alone
// still recognise most targets in dim light.
#include "training/object_training.h"

#include <algorithm>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sim/catalogue.h"
#include "sim/world_config.h"

namespace cogrec::training {
namespace {

constexpr double kMinPosterior = 0.9;

class ObjectTrainingTest : public ::testing::Test {
 protected:
  // Training renders every object: done once for the suite.
  static void SetUpTestSuite() {
    world_ = std::make_unique<sim::WorldConfig>(
        sim::LoadWorldConfig(std::string(COGREC_SOURCE_DIR) + "/worlds/homemate_room.yaml"));
    const sim::Catalogue catalogue = sim::LoadCatalogue(world_->catalogue_path);
    objects_ = std::make_unique<std::vector<std::string>>();
    targets_ = std::make_unique<std::vector<std::string>>();
    for (const auto& [name, entry] : catalogue.entries) {
      objects_->push_back(name);
      if (entry.role == sim::CatalogueEntry::Role::kTarget) targets_->push_back(name);
    }
    const TrainingParams params;  // as the build trains the shipped models
    report_ = std::make_unique<TrainingReport>();
    models_ = std::make_unique<recognition::ObjectModelSet>(
        TrainObjectModels(*world_, *objects_, params, report_.get()));
    std::cout << "training: " << report_->seconds << " s\n";
    for (const std::string& object : *objects_) {
      std::cout << "  " << object << ": " << report_->UsedViews(object) << " views used, "
                << report_->UnsegmentedViews(object) << " without a segment, "
                << report_->CollidingViews(object) << " poses skipped\n";
    }
  }
  static void TearDownTestSuite() {
    models_.reset();
    report_.reset();
    targets_.reset();
    objects_.reset();
    world_.reset();
  }

  // Held-out viewpoints: midway between the training azimuths (11.25 degrees from the nearest of
  // the 16), at a distance not trained on, with other sensor noise.
  static EvaluationParams HeldOut() {
    EvaluationParams params;
    params.distances_m = {1.1};
    params.azimuths = 16;
    params.azimuth_offset_steps = 0.5;
    params.seed = 2;
    if (TrainingParams{}.azimuths != 16) {
      ADD_FAILURE() << "the held-out azimuths are chosen between 16 training azimuths: choose anew";
    }
    return params;
  }

  // Under the bar: the feature rows where a rival's likelihood beats the object's own the most.
  static void PrintWeakest(const EvaluatedView& v) {
    const recognition::FeatureLikelihoods& L = v.likelihoods;
    const auto truth = static_cast<std::size_t>(
        std::find(L.objects.begin(), L.objects.end(), v.view.object) - L.objects.begin());
    for (std::size_t k = 0; k < L.per_feature.size(); ++k) {
      double rival = 0.0;
      std::string who;
      for (std::size_t i = 0; i < L.objects.size(); ++i) {
        if (i != truth && L.per_feature[k][i] > rival) rival = L.per_feature[k][i], who = L.objects[i];
      }
      if (rival > 2.0 * L.per_feature[k][truth]) {
        const std::string row = k < recognition::GeometricFeatures::kCount
                                    ? recognition::GeometricFeatures::kNames[k]
                                    : (k == recognition::kColourFeatureRow ? "colour" : "sift");
        std::cout << "      " << row << ": own " << L.per_feature[k][truth] << ", " << who << " "
                  << rival << "\n";
      }
    }
  }

  static void Print(const std::string& title, const EvaluationReport& report) {
    std::cout << title << " (" << report.seconds << " s)\n" << report.ConfusionMatrixText();
    for (const EvaluatedView& v : report.views) {
      if (v.view.base_collides) continue;
      std::cout << "  " << v.view.object << " d=" << v.view.distance_m
                << " az=" << v.view.azimuth_rad << " -> "
                << (v.best_match.empty() ? "(not segmented)" : v.best_match)
                << " p=" << v.best_posterior << " p_true=" << v.true_posterior << "\n";
      if (v.true_posterior < kMinPosterior && !v.likelihoods.objects.empty()) PrintWeakest(v);
    }
  }

  static std::unique_ptr<sim::WorldConfig> world_;
  static std::unique_ptr<std::vector<std::string>> objects_;
  static std::unique_ptr<std::vector<std::string>> targets_;
  static std::unique_ptr<TrainingReport> report_;
  static std::unique_ptr<recognition::ObjectModelSet> models_;
};

std::unique_ptr<sim::WorldConfig> ObjectTrainingTest::world_;
std::unique_ptr<std::vector<std::string>> ObjectTrainingTest::objects_;
std::unique_ptr<std::vector<std::string>> ObjectTrainingTest::targets_;
std::unique_ptr<TrainingReport> ObjectTrainingTest::report_;
std::unique_ptr<recognition::ObjectModelSet> ObjectTrainingTest::models_;

TEST_F(ObjectTrainingTest, LearnsOneModelPerCatalogueObject) {
  ASSERT_EQ(models_->names(), *objects_);
  std::string error;
  EXPECT_TRUE(models_->IsValid(&error)) << error;
  for (const std::string& object : *objects_) {
    EXPECT_GE(report_->UsedViews(object), 4) << object;
  }
}

// The bar: every object alone recognised as itself with posterior >= 0.9, here on every
// held-out view (88, 8 an object). Measured as shipped: 88 of 88 (81 before the top was taken at
// the third-highest cell and the colour sigmas halved; 23 of the former 66 views at first).
TEST_F(ObjectTrainingTest, NormalLightRecognisesEveryObjectAlone) {
  const EvaluationReport report = EvaluateRecognition(*world_, *objects_, *models_, HeldOut());
  const std::string matrix = report.ConfusionMatrixText();
  RecordProperty("confusion_matrix", matrix);
  Print("normal light, all features", report);
  for (const std::string& object : *objects_) {
    ASSERT_GT(report.Rendered(object), 0) << object;
    EXPECT_EQ(report.Correct(object, kMinPosterior), report.Rendered(object))
        << object << ": recognised as itself with posterior >= " << kMinPosterior << " in "
        << report.Correct(object, kMinPosterior) << " of " << report.Rendered(object)
        << " held-out views";
  }
}

TEST_F(ObjectTrainingTest, DimLightGeometricFeaturesRecogniseMostTargets) {
  EvaluationParams params = HeldOut();
  params.light_scales = {0.25};
  params.geometric_only = true;
  const EvaluationReport report = EvaluateRecognition(*world_, *targets_, *models_, params);
  RecordProperty("dim_geometric_confusion_matrix", report.ConfusionMatrixText());
  Print("dim light (0.25), geometric rows only", report);
  // A target is recognised when most of its rendered views best-match its own model.
  int recognised = 0;
  for (const std::string& target : *targets_) {
    if (2 * report.Correct(target, 0.0) > report.Rendered(target)) ++recognised;
  }
  RecordProperty("dim_geometric_targets_recognised", recognised);
  EXPECT_GE(recognised, 5) << "of " << targets_->size() << " targets";
}

TEST(ObjectTrainingParamsTest, RejectsBadViewSets) {
  std::string error;
  TrainingParams params;
  EXPECT_TRUE(params.IsValid(&error)) << error;
  params.light_scales = {-1.0};
  EXPECT_FALSE(params.IsValid(&error));
  EXPECT_NE(error.find("light_scales"), std::string::npos) << error;
  params = {};
  params.distances_m = {};
  EXPECT_FALSE(params.IsValid(&error));
  EXPECT_NE(error.find("distances_m"), std::string::npos) << error;
  params = {};
  params.azimuths = 0;
  EXPECT_FALSE(params.IsValid(&error));
  EXPECT_NE(error.find("azimuths"), std::string::npos) << error;
}

}  // namespace
}  // namespace cogrec::training
