#pragma once

// The contract of core/robot_backend.h as one suite of tests that every implementation runs:
// each backend's test binary gives a factory and instantiates the suite with it,
//
//   INSTANTIATE_TEST_SUITE_P(Sim, RobotBackendContract,
//                            ::testing::Values(BackendFactory{"sim", MakeSimHarness}),
//                            ::testing::PrintToStringParamName());
//
// The tests assert only what the header promises, so a backend that fails one breaks the
// contract (or the header says too little).
#include <functional>
#include <memory>
#include <ostream>
#include <string>

#include <gtest/gtest.h>

#include "core/robot_backend.h"

namespace cogrec::testing {

struct HarnessOptions {
  // The camera stops delivering after a few frames (a stream that stalls, a driver that dies).
  bool camera_stops = false;
};

// One backend under test with whatever it needs around it (a test bench, a ROS master and a
// robot node, a replayed Kinect dump); all of it goes when the harness is destroyed.
class BackendHarness {
 public:
  virtual ~BackendHarness() = default;
  virtual RobotBackend& backend() = 0;
};

struct BackendFactory {
  std::string name;
  // Throws when the backend cannot be made (the test fails with the message).
  std::function<std::unique_ptr<BackendHarness>(const HarnessOptions&)> make;
  // Why this backend cannot run here (the tests skip with it); empty when it can.
  std::function<std::string()> unavailable = [] { return std::string(); };
  // Whether the harness can make the camera stop (HarnessOptions::camera_stops).
  bool camera_can_stop = false;
};

inline std::ostream& operator<<(std::ostream& out, const BackendFactory& factory) {
  return out << factory.name;
}

class RobotBackendContract : public ::testing::TestWithParam<BackendFactory> {
 protected:
  void SetUp() override;
  // The backend, made on first use.
  RobotBackend& robot(const HarnessOptions& options = {});

 private:
  std::unique_ptr<BackendHarness> harness_;
};

}  // namespace cogrec::testing
