// Uses the installed recognition and search: a frame becomes a cloud, the head is aimed at a
// point. Prints "ok" and exits 0 when both give what they should.
#include <cmath>
#include <cstdio>

#include "core/rgbd_frame.h"
#include "recognition/cloud_io.h"
#include "search/action_space.h"
#include "search/camera_model.h"
#include "search/detection_model.h"
#include "search/search_params.h"

// The search's headers, its params and detection table included, do not pull in yaml-cpp.
#ifdef YAML_H_62B23520_7C8E_11DE_8A39_0800200C9A66
#error "search's public headers include yaml-cpp"
#endif

int main() {
  cogrec::RgbdFrame frame;
  frame.rgb_intrinsics.width = 4;
  frame.rgb_intrinsics.height = 3;
  frame.rgb.assign(4 * 3 * 3, 128);
  frame.depth_registered_m.assign(4 * 3, 1.5f);
  frame.depth_registered_m[0] = NAN;
  const cogrec::recognition::OrganizedCloud cloud = cogrec::recognition::CloudFromFrame(frame);
  int valid = 0;
  for (int i = 0; i < cloud.size(); ++i) valid += cloud.IsValid(i) ? 1 : 0;

  cogrec::search::CameraModel camera;
  camera.pan_min_rad = -3.0;
  camera.pan_max_rad = 3.0;
  camera.tilt_min_rad = -1.0;
  camera.tilt_max_rad = 0.5;
  double pan_rad = 0.0, tilt_rad = 0.0;
  // A point to the robot's left and below the head: pan positive, tilt down.
  cogrec::search::AimAt(camera, cogrec::BasePose2d{0.0, 0.0, 0.0}, Eigen::Vector3d(1.0, 1.0, 0.5),
                        &pan_rad, &tilt_rad);
  std::printf("valid %d, pan %.3f, tilt %.3f\n", valid, pan_rad, tilt_rad);
  if (valid != 11 || !(pan_rad > 0.5) || !(tilt_rad < 0.0)) return 1;
  std::printf("ok\n");
  return 0;
}
