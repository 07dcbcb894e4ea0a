// The backend contract (tests/core/robot_backend_contract.h) on the simulated robot: the test
// bench of the paper's room. Its camera cannot stop.
#include <memory>

#include <gtest/gtest.h>

#include "sim/sim_backend.h"
#include "sim/test_bench.h"
#include "sim/world_config.h"
#include "tests/core/robot_backend_contract.h"

namespace cogrec::testing {
namespace {

class SimHarness : public BackendHarness {
 public:
  SimHarness() : bench_(sim::LoadWorldConfig("worlds/homemate_room.yaml"), {}), robot_(&bench_) {}
  RobotBackend& backend() override { return robot_; }

 private:
  sim::TestBench bench_;
  sim::SimBackend robot_;
};

INSTANTIATE_TEST_SUITE_P(Sim, RobotBackendContract,
                         ::testing::Values(BackendFactory{
                             "sim",
                             [](const HarnessOptions&) -> std::unique_ptr<BackendHarness> {
                               return std::make_unique<SimHarness>();
                             }}),
                         ::testing::PrintToStringParamName());

}  // namespace
}  // namespace cogrec::testing
