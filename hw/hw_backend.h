#pragma once

#include <memory>

#include "core/robot_backend.h"
#include "hw/hw_params.h"

namespace cogrec::hw {

// The real robot for a scenario's hw block, with the head's joint limits from the robot's URDF.
// Throws InputError when this build has no ROS backend ("the ROS 1 backend was not compiled")
// or when a part of the robot does not answer at start (the message names it).
std::unique_ptr<RobotBackend> MakeHwBackend(const HwBackendParams& params,
                                            const HeadLimits& limits);

}  // namespace cogrec::hw
