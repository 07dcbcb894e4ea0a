// Adaptive confidence on rendered frames: the room of worlds/homemate_room.yaml with one object
// on its table, the lights scaled. The simulated Kinect's auto-exposure holds the mean level, so
// the light must come out of the image noise.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "recognition/recognizer.h"
#include "sim/world_config.h"
#include "tests/recognition/solo_frame.h"
#include "training/solo_views.h"

namespace cogrec::recognition {
namespace {

struct Look {
  RecognitionResult result;
  const RecognizedObject* object = nullptr;  // the solo object's segment, or nullptr
};

class AdaptiveConfidenceRenderTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    room_ = new sim::WorldConfig(
        sim::LoadWorldConfig(COGREC_SOURCE_DIR "/worlds/homemate_room.yaml"));
  }
  static void TearDownTestSuite() { delete room_; }

  // Seed 5 and these azimuths are apart from the training and evaluation views.
  static Look See(const std::string& object, double light, double distance_m,
                  double azimuth_rad = 0.4) {
    const sim::SimFrame frame =
        testing::CaptureSolo(*room_, object, light, distance_m, azimuth_rad, 5);
    Look look;
    look.result = Recognizer().Recognize(CloudFromFrame(frame.frame), frame.frame.X_WC,
                                         frame.frame.rgb_intrinsics);
    // Read the object back by id (ObjectOf): the pointer need not survive the return.
    look.object = training::MatchSoloObject(look.result, frame.labels);
    return look;
  }
  static sim::WorldConfig* room_;
};
sim::WorldConfig* AdaptiveConfidenceRenderTest::room_ = nullptr;

// The object of `look` by id (MatchSoloObject's pointer does not survive a move).
const RecognizedObject& ObjectOf(const Look& look, int id) {
  return look.result.objects.at(id - 1);
}

TEST_F(AdaptiveConfidenceRenderTest, IlluminationFollowsTheLightFactor) {
  std::vector<double> measured;
  for (double light : {0.15, 0.25, 0.6, 1.0}) {
    const Look look = See("yellow_cup", light, 1.1);
    measured.push_back(look.result.observation.illumination);
    EXPECT_EQ(look.result.observation.illumination, look.result.environment.illumination);
    RecordProperty("illumination_at_" + std::to_string(light), std::to_string(measured.back()));
  }
  for (std::size_t k = 1; k < measured.size(); ++k) {
    EXPECT_GT(measured[k], measured[k - 1]) << "light factor step " << k;
  }
  // On the light-factor scale of search/detection_model.yaml: within 0.1 of the factor.
  EXPECT_NEAR(measured[0], 0.15, 0.1);
  EXPECT_NEAR(measured[1], 0.25, 0.1);
  EXPECT_NEAR(measured[2], 0.6, 0.1);
  EXPECT_GT(measured[3], 0.85);
}

TEST_F(AdaptiveConfidenceRenderTest, PhotometricConfidenceIsLowerInTheDark) {
  const Look lit = See("red_can", 1.0, 1.1);
  const Look dark = See("red_can", 0.01, 1.1);
  ASSERT_NE(lit.object, nullptr);
  ASSERT_NE(dark.object, nullptr);
  const RecognizedObject& a = ObjectOf(lit, lit.object->id);
  const RecognizedObject& b = ObjectOf(dark, dark.object->id);
  EXPECT_LT(dark.result.environment.illumination, 0.5 * lit.result.environment.illumination);
  for (Feature f : {Feature::kColour, Feature::kSift}) {
    const int k = static_cast<int>(f);
    EXPECT_LT(b.environment_confidence[k], a.environment_confidence[k]) << ToString(f);
    EXPECT_LT(b.confidence[k], a.confidence[k]) << ToString(f);
  }
  // Depth does not see the light: geometry keeps its confidence.
  EXPECT_NEAR(b.environment_confidence[0], a.environment_confidence[0], 0.02);
}

TEST_F(AdaptiveConfidenceRenderTest, GeometricConfidenceFallsWithDistance) {
  const Look near = See("cereal_box_a", 1.0, 0.9, 0.0);
  const Look far = See("cereal_box_a", 1.0, 2.0, 0.0);
  ASSERT_NE(near.object, nullptr);
  ASSERT_NE(far.object, nullptr);
  const RecognizedObject& a = ObjectOf(near, near.object->id);
  const RecognizedObject& b = ObjectOf(far, far.object->id);
  EXPECT_GT(b.environment.distance_m, a.environment.distance_m + 0.8);
  EXPECT_GT(b.environment.depth_noise_m, 2.0 * a.environment.depth_noise_m);
  for (int f = 0; f < kGeometricFeatureCount; ++f) {
    EXPECT_LT(b.environment_confidence[f], a.environment_confidence[f]) << f;
  }
}

TEST_F(AdaptiveConfidenceRenderTest, ConfidencesStayInTheUnitInterval) {
  for (double light : {0.01, 0.25, 1.0}) {
    const Look look = See("white_bowl", light, 1.6, 1.2);
    ASSERT_FALSE(look.result.objects.empty()) << light;
    for (const RecognizedObject& object : look.result.objects) {
      for (int f = 0; f < kFeatureCount; ++f) {
        for (double c : {object.confidence[f], object.environment_confidence[f],
                         object.occlusion_confidence[f]}) {
          EXPECT_GE(c, 0.0);
          EXPECT_LE(c, 1.0);
        }
        EXPECT_NEAR(object.confidence[f],
                    object.environment_confidence[f] * object.occlusion_confidence[f], 1e-12);
      }
    }
  }
}

}  // namespace
}  // namespace cogrec::recognition
