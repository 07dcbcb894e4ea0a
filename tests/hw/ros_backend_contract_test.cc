// The backend contract (tests/core/robot_backend_contract.h) on the ROS backend against a real
// master and the test robot node, and the ROS backend's own fault of a head that stops short.
// Built twice: as ros_backend_contract_test with the camera on the ROS topics, and as
// freenect_backend_contract_test (COGREC_CONTRACT_FREENECT) with the camera through libfreenect,
// run with Debian's fakenect library replaying a dump that `cogrec record` wrote.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "hw/hw_backend.h"
#include "sim/robot_model.h"
#include "sim/world_config.h"
#include "tests/app/run_cogrec.h"
#include "tests/core/robot_backend_contract.h"
#include "tests/hw/ros/ros_test_robot.h"

namespace cogrec::testing {
namespace {

namespace fs = std::filesystem;

constexpr const char* kWorld = "worlds/homemate_room.yaml";

// One master for the whole process: roscpp keeps the first master URI it is given, so every
// backend of this process talks to this one. Stopped, its directory removed, at exit.
const RosMaster& Master() {
  struct ProcessMaster {
    ProcessMaster() : dir(FreshTestDir("cogrec_contract_master")) {
      master = std::make_unique<RosMaster>(dir);
    }
    ~ProcessMaster() {
      master.reset();
      fs::remove_all(dir);
    }
    fs::path dir;
    std::unique_ptr<RosMaster> master;
  };
  static const ProcessMaster process;
  return *process.master;
}

HeadLimits UrdfLimits() {
  return sim::RobotModel::Load(sim::LoadWorldConfig(kWorld).robot.urdf_path).head_limits();
}

// The test robot (its frames streamed, `extra` options) and the ROS backend on it.
class RosHarness : public BackendHarness {
 public:
  RosHarness(hw::CameraSource camera, const std::vector<std::string>& extra)
      : dir_(FreshTestDir("cogrec_contract_ros")), node_(dir_, WithStream(extra)) {
    params_.camera = camera;
    params_.master_uri = master_.uri();
    params_.connect_timeout_s = 10.0;
  }
  ~RosHarness() override {
    Close();
    node_.Stop();
    fs::remove_all(dir_);
  }

  // Disconnects the backend (and closes its camera).
  void Close() { backend_.reset(); }

  RobotBackend& backend() override {
    if (!backend_) backend_ = hw::MakeHwBackend(params_, UrdfLimits());
    return *backend_;
  }

 private:
  static std::vector<std::string> WithStream(std::vector<std::string> extra) {
    extra.push_back("--stream");
    return extra;
  }

  // The master before the node, which finds it through $ROS_MASTER_URI.
  const RosMaster& master_ = Master();
  fs::path dir_;
  TestRobotNode node_;
  hw::HwBackendParams params_;
  std::unique_ptr<RobotBackend> backend_;
};

#ifndef COGREC_CONTRACT_FREENECT

std::string RosUnavailable() {
  return RosmasterInstalled() ? "" : "rosmaster is not installed (python3-rosmaster)";
}

std::unique_ptr<BackendHarness> MakeRosHarness(const HarnessOptions& options) {
  std::vector<std::string> extra;
  if (options.camera_stops) extra = {"--images", "3"};
  return std::make_unique<RosHarness>(hw::CameraSource::kRos, extra);
}

INSTANTIATE_TEST_SUITE_P(Ros, RobotBackendContract,
                         ::testing::Values(BackendFactory{"ros", MakeRosHarness, RosUnavailable,
                                                          /*camera_can_stop=*/true}),
                         ::testing::PrintToStringParamName());

// A head that settles 0.1 rad short of every command: not reached after the timeout, with the
// angles where it stopped.
TEST(RosBackendHeadTest, AHeadThatStopsShortIsNotReachedAfterItsTimeout) {
  if (const std::string why = RosUnavailable(); !why.empty()) GTEST_SKIP() << why;
  RosHarness harness(hw::CameraSource::kRos, {"--head-stops-short", "0.1"});
  RobotBackend& robot = harness.backend();
  const double timeout_s = 1.0;
  for (const auto& [pan, tilt] : {std::pair{0.6, -0.5}, std::pair{-0.4, 0.2}}) {
    SCOPED_TRACE("pan " + std::to_string(pan) + ", tilt " + std::to_string(tilt));
    const HeadResult before = robot.SetPanTilt(pan, tilt, timeout_s);
    EXPECT_EQ(before.status, HeadResult::Status::kNotReached) << before.message;
    EXPECT_GE(before.duration_s, timeout_s);
    EXPECT_LT(before.duration_s, timeout_s + 1.0);
    // The joints approach from where they were and stop 0.1 rad before the command.
    EXPECT_NEAR(std::abs(before.pan_rad - pan), 0.1, 1e-6);
    EXPECT_NEAR(std::abs(before.tilt_rad - tilt), 0.1, 1e-6);
    char stopped[64];
    std::snprintf(stopped, sizeof(stopped), "the head stopped at pan %.1f deg",
                  before.pan_rad * 180.0 / M_PI);
    EXPECT_EQ(before.message.rfind(stopped, 0), 0u) << before.message;
    EXPECT_NE(before.message.find("within 1.0 s"), std::string::npos) << before.message;
  }
  // The frame after it is taken where the head stopped.
  const CaptureResult capture = robot.Capture();
  ASSERT_EQ(capture.status, CaptureResult::Status::kOk) << capture.message;
}

#else

constexpr const char* kFakenectLibraryDir = "/usr/lib/x86_64-linux-gnu/fakenect/";

// Whether this process runs with fakenect's libfreenect (CMake starts it with fakenect's
// library path, as /usr/bin/fakenect does).
bool UnderFakenect() {
  std::ifstream maps("/proc/self/maps");
  const std::string text((std::istreambuf_iterator<char>(maps)), {});
  return text.find(std::string(kFakenectLibraryDir) + "libfreenect.so") != std::string::npos;
}

std::string FakenectUnavailable() {
  if (!RosmasterInstalled()) return "rosmaster is not installed (python3-rosmaster)";
  if (!fs::exists(kFakenectLibraryDir)) {
    return "fakenect is not installed (Debian packages libfreenect-bin and libfreenect0.5)";
  }
  if (!UnderFakenect()) {
    return "not run with fakenect's libfreenect (run it through ctest, or as "
           "`fakenect DUMP freenect_backend_contract_test`)";
  }
  return "";
}

// The case study as `cogrec record` writes it, once per process (removed at exit).
const fs::path& Recorded() {
  struct RecordedDump {
    RecordedDump() : root(FreshTestDir("cogrec_contract_record")) {
      const RunResult r = RunCogrec("record scenarios/paper_case_study.yaml --quiet --fakenect " +
                                    (root / "dump").string());
      if (r.status != 0) throw std::runtime_error("cogrec record failed: " + r.stderr_text);
    }
    ~RecordedDump() { fs::remove_all(root); }
    fs::path root;
  };
  static const RecordedDump recorded;
  static const fs::path dump = recorded.root / "dump";
  return dump;
}

// A dump that streams the recorded first look `frames` times at 30 Hz (hard links to its files
// under the names fakenect paces by), with its registration.
void WriteStream(const fs::path& dir, int frames) {
  std::ifstream in(Recorded() / "frames.json");
  const nlohmann::json first = nlohmann::json::parse(in)["frames"][0];
  fs::create_directories(dir);
  fs::create_hard_link(Recorded() / "kinect_registration.json", dir / "kinect_registration.json");
  std::ofstream index(dir / "INDEX.txt");
  for (int k = 0; k < frames; ++k) {
    for (const auto& [type, key, extension] :
         {std::tuple{'a', "accel", "dump"}, std::tuple{'r', "rgb", "ppm"},
          std::tuple{'d', "depth", "pgm"}}) {
      char name[96];
      std::snprintf(name, sizeof(name), "%c-%f-%u.%s", type, 1.0 + k / 30.0, 33333u * k,
                    extension);
      fs::create_hard_link(Recorded() / first[key].get<std::string>(), dir / name);
      index << name << "\n";
    }
  }
}

// The ROS backend with its camera through libfreenect on a replayed stream: 20 s of it, or 3
// frames for a camera that stops. FAKENECT_PATH is read when the Kinect is opened.
class FreenectHarness : public BackendHarness {
 public:
  explicit FreenectHarness(const HarnessOptions& options)
      : dump_(FreshTestDir("cogrec_contract_fakenect")), ros_(hw::CameraSource::kFreenect, {}) {
    WriteStream(dump_, options.camera_stops ? 3 : 600);
    ::setenv("FAKENECT_PATH", dump_.c_str(), 1);
  }
  // The Kinect is closed before its dump goes: fakenect exits the process on a missing file.
  ~FreenectHarness() override {
    ros_.Close();
    fs::remove_all(dump_);
  }

  RobotBackend& backend() override { return ros_.backend(); }

 private:
  fs::path dump_;
  RosHarness ros_;
};

INSTANTIATE_TEST_SUITE_P(
    Fakenect, RobotBackendContract,
    ::testing::Values(BackendFactory{
        "fakenect",
        [](const HarnessOptions& options) -> std::unique_ptr<BackendHarness> {
          return std::make_unique<FreenectHarness>(options);
        },
        FakenectUnavailable, /*camera_can_stop=*/true}),
    ::testing::PrintToStringParamName());

#endif

}  // namespace
}  // namespace cogrec::testing
