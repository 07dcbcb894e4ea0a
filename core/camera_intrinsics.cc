#include "core/camera_intrinsics.h"

#include <cmath>

namespace cogrec {

double CameraIntrinsics::FovHorizontalRad() const { return 2.0 * std::atan(0.5 * width / fx); }
double CameraIntrinsics::FovVerticalRad() const { return 2.0 * std::atan(0.5 * height / fy); }

}  // namespace cogrec
