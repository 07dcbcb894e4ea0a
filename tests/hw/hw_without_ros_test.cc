// A build without ROS 1: this binary compiles the hw block reader, MakeHwBackend and the scenario
// loader from their sources without COGREC_HAVE_ROS, whether or not the rest of the build found
// ROS, so the path a robot-less machine takes is built and tested on every machine.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "core/input_error.h"
#include "errand/scenario.h"
#include "hw/hw_backend.h"
#include "hw/hw_params.h"

namespace cogrec {
namespace {

namespace fs = std::filesystem;
const fs::path kSource = COGREC_SOURCE_DIR;

class WithoutRosTest : public ::testing::Test {
 protected:
  std::string Write(const std::string& body) {
    path_ = fs::temp_directory_path() / ("hw_without_ros_" + std::to_string(::getpid()) + ".yaml");
    std::ofstream(path_) << "world: " << (kSource / "worlds/homemate_room.yaml").string()
                         << "\ntarget: yellow_cup\n"
                         << body;
    return path_.string();
  }
  void TearDown() override { fs::remove(path_); }
  fs::path path_;
};

TEST_F(WithoutRosTest, TheBuildSaysItHasNoHwBackend) { EXPECT_FALSE(hw::HwBackendBuilt()); }

TEST_F(WithoutRosTest, MakingTheHwBackendSaysRosWasNotCompiled) {
  try {
    hw::MakeHwBackend(hw::HwBackendParams{}, HeadLimits{});
    FAIL() << "MakeHwBackend returned a backend in a build without ROS";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("backend hw: the ROS 1 backend was not compiled", 0), 0u)
        << e.what();
  }
}

TEST_F(WithoutRosTest, AScenarioWithBackendHwNamesTheFileAndTheMissingBackend) {
  const std::string path = Write("backend: hw\nhw: {camera: freenect}\n");
  try {
    errand::LoadScenario(path);
    FAIL() << "a backend: hw scenario loaded in a build without ROS";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(
                  path + ": backend: hw needs the ROS 1 backend, which this build does not have", 0),
              0u)
        << e.what();
  }
}

TEST_F(WithoutRosTest, SimScenariosStillLoad) {
  const errand::Scenario scenario = errand::LoadScenario(Write("backend: sim\n"));
  EXPECT_EQ(scenario.backend, errand::Scenario::Backend::kSim);
  EXPECT_FALSE(scenario.hw.has_value());
}

}  // namespace
}  // namespace cogrec
