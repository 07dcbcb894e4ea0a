#include "tests/hw/ros/ros_test_robot.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <stdexcept>
#include <thread>

namespace cogrec::testing {
namespace {

namespace fs = std::filesystem;

// A TCP port nobody listens on now.
int FreePort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  address.sin_port = 0;
  ::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address));
  socklen_t length = sizeof(address);
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length);
  ::close(fd);
  return ntohs(address.sin_port);
}

bool Listening(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  address.sin_port = htons(static_cast<std::uint16_t>(port));
  const bool ok = ::connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof(address)) == 0;
  ::close(fd);
  return ok;
}

// Polls `done` every 50 ms for up to `timeout_s`, or until the process *pid has exited (then
// reaped, and *pid is -1).
bool WaitFor(const std::function<bool()>& done, double timeout_s, pid_t* pid) {
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!done()) {
    if (::waitpid(*pid, nullptr, WNOHANG) == *pid) {
      *pid = -1;
      return false;
    }
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return true;
}

}  // namespace

bool RosmasterInstalled() {
  return std::system("command -v rosmaster > /dev/null 2>&1") == 0;
}

pid_t StartProcess(const std::vector<std::string>& args, const fs::path& log) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setpgid(0, 0);
    // Stopped with the test process too when that dies without stopping it.
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    std::freopen(log.c_str(), "w", stdout);
    std::freopen(log.c_str(), "a", stderr);
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execvp(argv[0], argv.data());
    std::_Exit(127);
  }
  return pid;
}

void StopProcess(pid_t pid) {
  if (pid <= 0) return;
  ::kill(pid, SIGTERM);
  for (int k = 0; k < 50; ++k) {
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
}

RosMaster::RosMaster(const fs::path& dir) : port_(FreePort()) {
  uri_ = "http://127.0.0.1:" + std::to_string(port_) + "/";
  ::setenv("ROS_MASTER_URI", uri_.c_str(), 1);
  ::setenv("ROS_IP", "127.0.0.1", 1);
  ::setenv("ROS_HOME", dir.c_str(), 1);
  pid_ = StartProcess({"rosmaster", "--core", "-p", std::to_string(port_)}, dir / "master.log");
  if (!WaitFor([&] { return Listening(port_); }, 10.0, &pid_)) {
    StopProcess(pid_);
    throw std::runtime_error("rosmaster did not start on port " + std::to_string(port_) +
                             "; see " + (dir / "master.log").string());
  }
}

RosMaster::~RosMaster() { StopProcess(pid_); }

TestRobotNode::TestRobotNode(const fs::path& dir, const std::vector<std::string>& extra)
    : log_(dir / "robot.log") {
  const fs::path ready = dir / "robot.ready";
  fs::remove(ready);
  std::vector<std::string> args = {TEST_ROBOT_NODE, "--world",
                                   std::string(COGREC_SOURCE_DIR) + "/worlds/homemate_room.yaml",
                                   "--seed", "7", "--ready", ready.string()};
  args.insert(args.end(), extra.begin(), extra.end());
  pid_ = StartProcess(args, log_);
  if (!WaitFor([&] { return fs::exists(ready); }, 30.0, &pid_)) {
    Stop();
    throw std::runtime_error("the test robot did not start; see " + log_.string());
  }
}

void TestRobotNode::Stop() {
  StopProcess(pid_);
  pid_ = -1;
}

}  // namespace cogrec::testing
