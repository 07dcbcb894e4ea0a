#include "sim/robot_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "core/input_error.h"

namespace cogrec::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTol = 1e-9;

std::string SourceDir() {
  const char* dir = std::getenv("COGREC_SOURCE_DIR");
  return dir ? dir : ".";
}

std::string UrdfPath() { return SourceDir() + "/models/robot/homemate.urdf"; }

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// Writes `text` to a file in the temp directory named after the running test.
std::string WriteTempFile(const std::string& text) {
  const auto* info = testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path path =
      std::filesystem::temp_directory_path() / (std::string("cogrec_") + info->name() + ".urdf");
  std::ofstream(path) << text;
  return path.string();
}

std::string ReplaceOnce(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// Expects Load(path) to throw InputError whose message contains each of `parts`.
void ExpectLoadError(const std::string& path, std::initializer_list<std::string> parts) {
  try {
    RobotModel::Load(path);
    FAIL() << "no InputError for " << path;
  } catch (const InputError& error) {
    const std::string message = error.what();
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
    for (const std::string& part : parts) {
      EXPECT_NE(message.find(part), std::string::npos) << "'" << part << "' not in: " << message;
    }
  }
}

void ExpectVectorNear(const Eigen::Vector3d& actual, const Eigen::Vector3d& expected,
                      double tolerance) {
  EXPECT_LT((actual - expected).norm(), tolerance)
      << "actual " << actual.transpose() << ", expected " << expected.transpose();
}

TEST(RobotModelTest, ReadsBaseAndLimits) {
  const RobotModel model = RobotModel::Load(UrdfPath());
  EXPECT_DOUBLE_EQ(model.base_radius_m(), 0.25);
  EXPECT_DOUBLE_EQ(model.base_height_m(), 0.3);
  // The Kinect body's top: camera_link at 1.20 m plus half its 4 cm height.
  EXPECT_NEAR(model.height_m(), 1.22, kTol);
  EXPECT_NEAR(model.pan_min_rad(), -170.0 * kPi / 180.0, 1e-5);
  EXPECT_NEAR(model.pan_max_rad(), 170.0 * kPi / 180.0, 1e-5);
  EXPECT_NEAR(model.tilt_min_rad(), -60.0 * kPi / 180.0, 1e-4);
  EXPECT_NEAR(model.tilt_max_rad(), 30.0 * kPi / 180.0, 1e-4);
  EXPECT_EQ(model.urdf_path(), UrdfPath());
}

TEST(RobotModelTest, OpticalAxesAtZeroFollowRosConvention) {
  const RobotModel model = RobotModel::Load(UrdfPath());
  const RigidTransform X_WC = model.X_WRgb(BasePose2d{}.ToTransform(), 0.0, 0.0);
  const Eigen::Matrix3d R = X_WC.linear();
  ExpectVectorNear(R.col(2), Eigen::Vector3d::UnitX(), 1e-9);   // forward
  ExpectVectorNear(R.col(0), -Eigen::Vector3d::UnitY(), 1e-9);  // right
  ExpectVectorNear(R.col(1), -Eigen::Vector3d::UnitZ(), 1e-9);  // down
  ExpectVectorNear(X_WC.translation(), Eigen::Vector3d(0.035, -0.025, 1.20), kTol);
}

// Hand-computed chain: the tilt axis at 1.17 m above the base centre, the RGB camera at
// (0.035, -0.025, 0.03) from it in tilt_link; tilt turns about -y (positive looks up).
TEST(RobotModelTest, CameraPoseMatchesHandComputedChain) {
  const RobotModel model = RobotModel::Load(UrdfPath());
  const BasePose2d base{0.5, 1.0, 0.4};
  const double pan = 30.0 * kPi / 180.0;
  const double tilt = 20.0 * kPi / 180.0;
  const RigidTransform X_WC = model.X_WRgb(base.ToTransform(), pan, tilt);

  const double heading = base.yaw_rad + pan;
  const double a = 0.035, b = -0.025, c = 0.03;
  const Eigen::Vector3d p_T(a * std::cos(tilt) - c * std::sin(tilt), b,
                            a * std::sin(tilt) + c * std::cos(tilt));
  const Eigen::Vector3d p_W = Eigen::Vector3d(base.x_m, base.y_m, 1.17) +
                              Eigen::AngleAxisd(heading, Eigen::Vector3d::UnitZ()) * p_T;
  ExpectVectorNear(X_WC.translation(), p_W, kTol);

  const Eigen::Vector3d forward_W(std::cos(tilt) * std::cos(heading),
                                  std::cos(tilt) * std::sin(heading), std::sin(tilt));
  const Eigen::Vector3d right_W(std::sin(heading), -std::cos(heading), 0.0);
  ExpectVectorNear(X_WC.linear().col(2), forward_W, 1e-9);
  ExpectVectorNear(X_WC.linear().col(0), right_W, 1e-9);
  ExpectVectorNear(X_WC.linear().col(1), forward_W.cross(right_W), 1e-9);
  // Looking up: the forward axis climbs.
  EXPECT_GT(X_WC.linear()(2, 2), 0.3);
}

TEST(RobotModelTest, NegativeTiltLooksDown) {
  const RobotModel model = RobotModel::Load(UrdfPath());
  const RigidTransform X_WC = model.X_WRgb(BasePose2d{}.ToTransform(), 0.0, -0.5);
  EXPECT_NEAR(X_WC.linear()(2, 2), -std::sin(0.5), 1e-9);
}

TEST(RobotModelTest, RgbIsTwoAndAHalfCentimetresRightOfDepth) {
  const RobotModel model = RobotModel::Load(UrdfPath());
  const RigidTransform X_WB = BasePose2d{1.2, 0.7, -2.0}.ToTransform();
  for (const double pan : {-1.0, 0.0, 2.5}) {
    for (const double tilt : {-1.0, 0.0, 0.4}) {
      const RigidTransform X_WRgb = model.X_WRgb(X_WB, pan, tilt);
      const RigidTransform X_WDepth = model.X_WDepth(X_WB, pan, tilt);
      const Eigen::Vector3d p_DRgb = X_WDepth.inverse() * X_WRgb.translation();
      ExpectVectorNear(p_DRgb, Eigen::Vector3d(0.025, 0.0, 0.0), 1e-9);
      EXPECT_LT((X_WRgb.linear() - X_WDepth.linear()).norm(), 1e-12);
    }
  }
}

TEST(RobotModelTest, GarbageXmlIsAParseError) {
  const std::string path = WriteTempFile("<robot name='x'><link name='base_link'></robt>\n%%");
  ExpectLoadError(path, {path + ": cannot parse URDF: "});
}

TEST(RobotModelTest, MissingFileIsAReadError) {
  const std::string path = "/nonexistent/cogrec/homemate.urdf";
  ExpectLoadError(path, {path + ": cannot read URDF: No such file"});
}

TEST(RobotModelTest, MissingTiltJointIsNamed) {
  const std::string text =
      ReplaceOnce(ReadFile(UrdfPath()), "name=\"tilt_joint\"", "name=\"head_tilt_joint\"");
  const std::string path = WriteTempFile(text);
  ExpectLoadError(path, {path + ": missing joint 'tilt_joint' (required: pan_joint, tilt_joint)"});
}

TEST(RobotModelTest, MissingOpticalFrameIsNamed) {
  std::string text = ReadFile(UrdfPath());
  text = ReplaceOnce(text, "<link name=\"camera_rgb_optical_frame\"/>",
                     "<link name=\"camera_rgb_optical\"/>");
  text = ReplaceOnce(text, "<child link=\"camera_rgb_optical_frame\"/>",
                     "<child link=\"camera_rgb_optical\"/>");
  const std::string path = WriteTempFile(text);
  ExpectLoadError(path, {path + ": missing link 'camera_rgb_optical_frame'"});
}

TEST(RobotModelTest, FixedPanJointIsAWrongType) {
  const std::string text =
      ReplaceOnce(ReadFile(UrdfPath()), "<joint name=\"pan_joint\" type=\"revolute\">",
                  "<joint name=\"pan_joint\" type=\"fixed\">");
  const std::string path = WriteTempFile(text);
  ExpectLoadError(path, {path + ": joint 'pan_joint' must be revolute (with limits), got fixed"});
}

}  // namespace
}  // namespace cogrec::sim
