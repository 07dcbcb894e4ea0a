#include "hw/hw_backend.h"

#include "core/input_error.h"
#ifdef COGREC_HAVE_ROS
#include "hw/ros_backend.h"
#endif

namespace cogrec::hw {

std::unique_ptr<RobotBackend> MakeHwBackend(const HwBackendParams& params,
                                            const HeadLimits& limits) {
#ifdef COGREC_HAVE_ROS
  return std::make_unique<RosBackend>(params, limits);
#else
  (void)params;
  (void)limits;
  throw InputError(
      "backend hw: the ROS 1 backend was not compiled (ROS 1 was not found when this build was "
      "configured; install it with scripts/install-deps and configure again)");
#endif
}

}  // namespace cogrec::hw
