#pragma once

// A ROS master on a free loopback port and the test robot node (test_robot_node.cc) for the ROS
// tests; every process started here is stopped by its pid.
#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

namespace cogrec::testing {

// Whether rosmaster is installed (python3-rosmaster); the ROS tests skip without it.
bool RosmasterInstalled();

// A child process in its own process group, its output to `log`.
pid_t StartProcess(const std::vector<std::string>& args, const std::filesystem::path& log);
// SIGTERM, then SIGKILL after 5 s; waits for it. Nothing for pid <= 0.
void StopProcess(pid_t pid);

// `rosmaster --core` on a free loopback port, its log in `dir`; ROS_MASTER_URI, ROS_IP and
// ROS_HOME are set for this process and the ones it starts. Throws std::runtime_error when it
// does not listen within 10 s.
class RosMaster {
 public:
  explicit RosMaster(const std::filesystem::path& dir);
  ~RosMaster();
  RosMaster(const RosMaster&) = delete;
  RosMaster& operator=(const RosMaster&) = delete;

  const std::string& uri() const { return uri_; }

 private:
  int port_ = 0;
  std::string uri_;
  pid_t pid_ = -1;
};

// test_robot_node on the homemate room with seed 7 and `extra` options, its log in
// dir/robot.log. Throws std::runtime_error when it is not ready within 30 s.
class TestRobotNode {
 public:
  TestRobotNode(const std::filesystem::path& dir, const std::vector<std::string>& extra);
  ~TestRobotNode() { Stop(); }
  TestRobotNode(const TestRobotNode&) = delete;
  TestRobotNode& operator=(const TestRobotNode&) = delete;

  void Stop();
  const std::filesystem::path& log() const { return log_; }

 private:
  std::filesystem::path log_;
  pid_t pid_ = -1;
};

}  // namespace cogrec::testing
