// The detection table: lookup and the loader's one-line errors on malformed tables.
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "core/input_error.h"
#include "search/detection_model.h"

namespace cogrec::search {
namespace {

const char* kValid = R"(format: cogrec_detection_table_v1
calibrated: false
interpolation: trilinear
distance_bins_m: [1.0, 3.0]
angle_bins_deg: [0, 90]
light_bins: [0.0, 1.0]
algorithms:
  - name: sift
    detection_rate:
      - [[0.0, 1.0], [0.0, 0.5]]
      - [[0.0, 0.5], [0.0, 0.25]]
)";

std::string Write(const std::string& name, const std::string& text) {
  const std::string path = (std::filesystem::temp_directory_path() / name).string();
  std::ofstream(path) << text;
  return path;
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST(SearchDetectionModelTest, TrilinearLookupAndClamping) {
  const DetectionModel model = LoadDetectionModel(Write("cogrec_det_ok.yaml", kValid));
  const int sift = model.AlgorithmIndex("sift");
  EXPECT_NEAR(model.Rate(sift, 1.0, 0.0, 1.0), 1.0, 1e-12);
  EXPECT_NEAR(model.Rate(sift, 2.0, 0.0, 1.0), 0.75, 1e-12);
  EXPECT_NEAR(model.Rate(sift, 2.0, M_PI / 4, 1.0), 0.5625, 1e-12);
  EXPECT_NEAR(model.Rate(sift, 2.0, M_PI / 4, 0.5), 0.28125, 1e-12);
  // Outside the bins: the outermost values.
  EXPECT_NEAR(model.Rate(sift, 0.2, 0.0, 1.0), 1.0, 1e-12);
  EXPECT_NEAR(model.Rate(sift, 9.0, 0.0, 1.0), 0.5, 1e-12);
  EXPECT_FALSE(model.calibrated());
}

// Rates are probabilities: between bins of rate 1 the interpolation's rounding must not give
// 1 + 2e-16, which would make the belief update's 1 - d negative.
TEST(SearchDetectionModelTest, TrilinearRateNeverLeavesZeroToOne) {
  const DetectionModel model = LoadDetectionModel(Write(
      "cogrec_det_ones.yaml",
      Replace(kValid, "      - [[0.0, 1.0], [0.0, 0.5]]\n      - [[0.0, 0.5], [0.0, 0.25]]",
              "      - [[1.0, 1.0], [1.0, 1.0]]\n      - [[1.0, 1.0], [1.0, 1.0]]")));
  for (int k = 0; k < 2000; ++k) {
    const double distance = 1.0 + 2.0 * ((k * 37) % 1000) / 1000.0;
    const double angle = M_PI / 2 * ((k * 53) % 997) / 997.0;
    const double light = ((k * 71) % 991) / 991.0;
    const double rate = model.Rate(0, distance, angle, light);
    ASSERT_LE(rate, 1.0) << distance << " m, " << angle << " rad, light " << light;
    ASSERT_GE(rate, 0.0);
  }
}

TEST(SearchDetectionModelTest, NearestLookup) {
  const DetectionModel model = LoadDetectionModel(Write(
      "cogrec_det_nearest.yaml", Replace(kValid, "interpolation: trilinear", "interpolation: nearest")));
  EXPECT_NEAR(model.Rate(0, 1.9, 0.0, 1.0), 1.0, 1e-12);
  EXPECT_NEAR(model.Rate(0, 2.1, 0.0, 1.0), 0.5, 1e-12);
}

TEST(SearchDetectionModelTest, UnknownAlgorithmListsTheValidOnes) {
  const DetectionModel model = LoadDetectionModel(Write("cogrec_det_ok2.yaml", kValid));
  try {
    model.AlgorithmIndex("orb");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("valid: sift"), std::string::npos) << e.what();
  }
}

TEST(SearchDetectionModelTest, ShippedProvisionalTableLoadsAndSaysItIsNotCalibrated) {
  const DetectionModel model = LoadDetectionModel("search/detection_model_provisional.yaml");
  EXPECT_FALSE(model.calibrated());
  const int sift = model.AlgorithmIndex("sift");
  // Falls with distance and with dimmer light.
  EXPECT_GT(model.Rate(sift, 1.0, 0.2, 1.0), model.Rate(sift, 3.5, 0.2, 1.0));
  EXPECT_GT(model.Rate(sift, 1.5, 0.2, 1.0), model.Rate(sift, 1.5, 0.2, 0.3));
  std::ifstream file("search/detection_model_provisional.yaml");
  std::string header;
  std::getline(file, header);
  EXPECT_NE(header.find("NOT calibrated"), std::string::npos);
}

struct BadTable {
  const char* name;
  std::string text;
  const char* expected;  // a piece of the one-line message
};

class SearchDetectionModelBadInputTest : public testing::TestWithParam<BadTable> {};

TEST_P(SearchDetectionModelBadInputTest, RejectedWithOneLineError) {
  const BadTable& bad = GetParam();
  const std::string path = Write(std::string("cogrec_det_") + bad.name + ".yaml", bad.text);
  try {
    LoadDetectionModel(path);
    FAIL() << "accepted " << bad.name;
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    EXPECT_EQ(message.rfind(path, 0), 0u) << message;
    EXPECT_NE(message.find(bad.expected), std::string::npos) << message;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Malformed, SearchDetectionModelBadInputTest,
    testing::Values(
        BadTable{"format", Replace(kValid, "cogrec_detection_table_v1", "v0"), "format: must be"},
        BadTable{"unknown_key", std::string(kValid) + "extra: 1\n", "extra: unknown key"},
        BadTable{"decreasing", Replace(kValid, "[1.0, 3.0]", "[3.0, 1.0]"),
                 "distance_bins_m: must be strictly increasing"},
        BadTable{"angle", Replace(kValid, "[0, 90]", "[0, 120]"), "angle_bins_deg"},
        BadTable{"light", Replace(kValid, "[0.0, 1.0]\nalg", "[0.0, 2.0]\nalg"), "light_bins"},
        BadTable{"rate_range", Replace(kValid, "[0.0, 0.5]]\n      - ", "[0.0, 1.5]]\n      - "),
                 "rates must be numbers in [0, 1]"},
        BadTable{"shape", Replace(kValid, "      - [[0.0, 0.5], [0.0, 0.25]]\n", ""),
                 "detection_rate: must be 2 (distance) x 2 (angle) x 2 (light)"},
        BadTable{"inner_shape", Replace(kValid, "[[0.0, 0.5], [0.0, 0.25]]", "[[0.0, 0.5]]"),
                 "detection_rate[1]"},
        BadTable{"no_algorithms", Replace(kValid, "algorithms:", "algorithms: []\nx:"),
                 "must list at least one algorithm"},
        BadTable{"interpolation", Replace(kValid, "trilinear", "cubic"),
                 "valid: trilinear, nearest"},
        BadTable{"missing_bins", Replace(kValid, "light_bins: [0.0, 1.0]\n", ""),
                 "light_bins: is required"},
        BadTable{"algorithm_key", Replace(kValid, "  - name: sift", "  - name: sift\n    gain: 2"),
                 "algorithms[0].gain: unknown key"}),
    [](const testing::TestParamInfo<BadTable>& info) { return std::string(info.param.name); });

TEST(SearchDetectionModelTest, MissingFileIsOneLine) {
  EXPECT_THROW(LoadDetectionModel("/nonexistent/table.yaml"), InputError);
}

}  // namespace
}  // namespace cogrec::search
