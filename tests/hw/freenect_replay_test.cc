// The Kinect driver on recorded frames: `cogrec record` writes the case study as a fakenect dump,
// Debian's fakenect replays it through the real libfreenect API into hw::FreenectCamera (in
// freenect_replay_probe), and the delivered frames are compared with the bench's.
#include <sys/wait.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "errand/scenario.h"
#include "errand/scenario_run.h"
#include "hw/fakenect_dump.h"
#include "hw/kinect_registration.h"
#include "recognition/cloud_io.h"
#include "recognition/recognizer.h"
#include "tests/app/run_cogrec.h"

namespace cogrec::hw {
namespace {

namespace fs = std::filesystem;

constexpr const char* kScenario = "scenarios/paper_case_study.yaml";
constexpr const char* kFakenect = "/usr/bin/fakenect";
constexpr const char* kFakenectLibrary = "/usr/lib/x86_64-linux-gnu/fakenect/libfreenect.so.0.5";

template <typename T>
std::vector<T> ReadRaw(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), {});
  std::vector<T> data(bytes.size() / sizeof(T));
  std::memcpy(data.data(), bytes.data(), data.size() * sizeof(T));
  return data;
}

nlohmann::json ReadJson(const fs::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

RigidTransform TransformOf(const nlohmann::json& row_major) {
  RigidTransform X = RigidTransform::Identity();
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 4; ++col) X.matrix()(row, col) = row_major[4 * row + col];
  }
  return X;
}

// Runs the probe under fakenect on `dump`; a hang is cut by `timeout` after 60 s.
nlohmann::json Replay(const fs::path& dump, int frames, const fs::path& out, double timeout_s) {
  const std::string command = "timeout 60 " + std::string(kFakenect) + " " + dump.string() + " " +
                              FREENECT_REPLAY_PROBE + " --frames " + std::to_string(frames) +
                              " --timeout " + std::to_string(timeout_s) + " --out " +
                              out.string() + " > " + (out.string() + ".log") + " 2>&1";
  fs::create_directories(out);
  const int status = std::system(command.c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0)
      << command << " exited with " << status;
  return ReadJson(out / "captures.json");
}

// What one frame's recognition says, for comparing two frames of the same view.
struct Recognized {
  std::multiset<std::string> objects;
  double target_posterior = 0.0;
};

Recognized Recognize(const recognition::Recognizer& recognizer, const RgbdFrame& frame) {
  const recognition::RecognitionResult result =
      recognizer.Recognize(recognition::CloudFromFrame(frame), frame.X_WC, frame.rgb_intrinsics);
  Recognized r;
  for (const ObservedObject& object : result.observation.objects) {
    r.objects.insert(object.best_match);
    r.target_posterior = std::max(r.target_posterior, object.target_posterior);
  }
  return r;
}

class FreenectReplayTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(kFakenect) || !fs::exists(kFakenectLibrary)) {
      GTEST_SKIP() << "fakenect is not installed (Debian packages libfreenect-bin and "
                      "libfreenect0.5; scripts/install-deps installs them)";
    }
    root_ = fs::temp_directory_path() / ("cogrec_fakenect_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
  }
  void TearDown() override {
    if (!root_.empty()) fs::remove_all(root_);
  }

  // Records the case study once per test binary run into root_/dump.
  fs::path Record() {
    const fs::path dump = root_ / "dump";
    const auto r = cogrec::testing::RunCogrec(std::string("record ") + kScenario +
                                              " --quiet --fakenect " + dump.string());
    EXPECT_EQ(r.status, 0) << r.stderr_text;
    return dump;
  }

  fs::path root_;
};

TEST_F(FreenectReplayTest, ReplayedCaseStudyMatchesTheBench) {
  const fs::path dump = Record();
  ASSERT_TRUE(fs::exists(dump / "INDEX.txt"));
  const nlohmann::json recorded = ReadJson(dump / "frames.json");
  const int looks = static_cast<int>(recorded["frames"].size());
  ASSERT_GE(looks, 2);
  const KinectRegistration registration =
      ReadKinectRegistration(dump / "kinect_registration.json");

  // The bench's frames of the same run (same scenario and seed: the same frames, bit for bit).
  const errand::Scenario scenario = errand::LoadScenario(kScenario);
  std::vector<RgbdFrame> sim_frames;
  errand::RunOptions options;
  options.models_path = errand::DefaultObjectModelsPath();
  options.on_look = [&](const errand::LookRecord& look) { sim_frames.push_back(look.frame); };
  errand::RunScenario(scenario, options);
  ASSERT_EQ(static_cast<int>(sim_frames.size()), looks);

  const auto start = std::chrono::steady_clock::now();
  const nlohmann::json captures = Replay(dump, looks, root_ / "replay", 2.0);
  const double replay_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(static_cast<int>(captures.size()), looks) << captures.dump(2);

  const recognition::Recognizer recognizer(
      scenario.recognition, recognition::ReadObjectModels(options.models_path), scenario.target);
  for (int k = 0; k < looks; ++k) {
    SCOPED_TRACE("look " + std::to_string(k + 1));
    const nlohmann::json& c = captures[k];
    ASSERT_EQ(c["status"], "frame") << c["message"];
    EXPECT_EQ(c["registration"].get<std::string>(), (dump / "kinect_registration.json").string());
    EXPECT_EQ(c["depth_timestamp"], recorded["frames"][k]["timestamp"]);
    const RgbdFrame& sim = sim_frames[k];
    const std::string name = "frame_" + std::to_string(k);
    RgbdFrame replay;
    replay.rgb_intrinsics = registration.rgb;
    replay.depth_intrinsics = registration.depth;
    replay.X_WC = TransformOf(recorded["frames"][k]["X_WC"]);
    replay.X_WD = TransformOf(recorded["frames"][k]["X_WD"]);
    replay.rgb = ReadRaw<std::uint8_t>(root_ / "replay" / (name + ".rgb"));
    replay.depth_registered_m = ReadRaw<float>(root_ / "replay" / (name + ".depth_f32"));
    replay.raw_disparity = ReadRaw<std::uint16_t>(root_ / "replay" / (name + ".raw_u16"));
    EXPECT_TRUE(replay.X_WC.isApprox(sim.X_WC, 1e-12));
    EXPECT_EQ(replay.raw_disparity, sim.raw_disparity) << "the dump's disparity is not the bench's";
    EXPECT_EQ(replay.rgb, sim.rgb);

    // Depth within one quantisation step where both read; the same holes up to 1 %.
    ASSERT_EQ(replay.depth_registered_m.size(), sim.depth_registered_m.size());
    int both = 0, beyond_step = 0, hole_mismatch = 0;
    double max_diff_m = 0.0;
    for (std::size_t i = 0; i < sim.depth_registered_m.size(); ++i) {
      const float a = sim.depth_registered_m[i], b = replay.depth_registered_m[i];
      if (std::isnan(a) != std::isnan(b)) ++hole_mismatch;
      if (std::isnan(a) || std::isnan(b)) continue;
      ++both;
      const double diff = std::abs(double(a) - double(b));
      max_diff_m = std::max(max_diff_m, diff);
      if (diff > registration.QuantisationStepM(a) + 1e-6) ++beyond_step;
    }
    const double mismatch_fraction = hole_mismatch / double(sim.depth_registered_m.size());
    std::printf("look %d: %d pixels with depth in both, max |difference| %.6f m, %d beyond one "
                "step, hole mismatch %.4f %%\n",
                k + 1, both, max_diff_m, beyond_step, 100.0 * mismatch_fraction);
    EXPECT_GT(both, 100000);
    EXPECT_EQ(beyond_step, 0);
    EXPECT_LT(mismatch_fraction, 0.01);

    // Gravity from the accelerometer dump: within its 1/819 g counts of the camera's pose.
    ASSERT_TRUE(c.contains("gravity_D"));
    const Eigen::Vector3d gravity_D(c["gravity_D"][0], c["gravity_D"][1], c["gravity_D"][2]);
    const Eigen::Vector3d expected_D =
        sim.X_WD.linear().transpose() * Eigen::Vector3d(0.0, 0.0, -kStandardGravity);
    const double angle_deg =
        std::acos(std::clamp(gravity_D.normalized().dot(expected_D.normalized()), -1.0, 1.0)) *
        180.0 / M_PI;
    std::printf("look %d: gravity %.3f deg from the pose's\n", k + 1, angle_deg);
    EXPECT_LT(angle_deg, 0.2);

    // Recognition on the replayed frame says what it says on the bench's.
    const Recognized on_sim = Recognize(recognizer, sim);
    const Recognized on_replay = Recognize(recognizer, replay);
    std::printf("look %d: %zu objects; target posterior %.4f on the bench, %.4f replayed\n",
                k + 1, on_sim.objects.size(), on_sim.target_posterior,
                on_replay.target_posterior);
    EXPECT_EQ(on_replay.objects, on_sim.objects);
    EXPECT_NEAR(on_replay.target_posterior, on_sim.target_posterior, 0.05);
  }
  std::printf("replay of %d looks through fakenect: %.2f s\n", looks, replay_s);
}

TEST_F(FreenectReplayTest, StalledStreamIsATimeoutNotAHang) {
  const fs::path dump = Record();
  ASSERT_TRUE(fs::exists(dump / "INDEX.txt"));
  // The stream stops after the first look: INDEX.txt keeps its first three lines (a, r, d).
  // (Deleting the later files instead would not do: fakenect exits when a listed file is gone.)
  std::vector<std::string> lines;
  {
    std::ifstream in(dump / "INDEX.txt");
    for (std::string line; std::getline(in, line);) lines.push_back(line);
  }
  ASSERT_GE(lines.size(), 6u);
  {
    std::ofstream out(dump / "INDEX.txt", std::ios::trunc);
    for (int i = 0; i < 3; ++i) out << lines[i] << "\n";
  }
  const auto start = std::chrono::steady_clock::now();
  const nlohmann::json captures = Replay(dump, 2, root_ / "replay", 2.0);
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ASSERT_EQ(captures.size(), 2u) << captures.dump(2);
  EXPECT_EQ(captures[0]["status"], "frame");
  EXPECT_EQ(captures[1]["status"], "timeout") << captures[1].dump();
  const double waited_s = captures[1]["elapsed_s"];
  std::printf("stalled stream: timeout after %.3f s (%s); whole replay %.2f s\n", waited_s,
              captures[1]["message"].get<std::string>().c_str(), wall_s);
  EXPECT_GE(waited_s, 1.99);
  EXPECT_LT(waited_s, 2.5);
  EXPECT_LT(wall_s, 10.0);
}

}  // namespace
}  // namespace cogrec::hw
