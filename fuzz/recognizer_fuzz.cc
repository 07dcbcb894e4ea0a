// libFuzzer target: the recognizer on arbitrary depth images, as `cogrec recognize` runs it on a
// frame (CloudFromFrame, then Recognizer::Recognize without object models: contexts, octree,
// segmentation, occlusion boundary cells, features), seeded with fuzz/corpus/recognizer (a table
// with boxes, an empty frame, extremes; fuzz/make_seed_corpus.py). An input is
//   u8 width - 1 (mod 128), u8 height - 1 (mod 96), u16 focal length [0.01 px] + 10 px,
//   u8 flags (bit 0: the camera pose is known), u8 camera height [cm], u8 tilt below level [deg],
//   then u16 per depth pixel, row-major: 0 NaN, 1 zero, 2 -0.5 m, 3 +inf, 4 -inf, 5 1e30 m,
//   6 1e-30 m, otherwise millimetres; then 3 bytes of RGB a pixel. What is missing is NaN, grey.
// The frame must be recognized or rejected with InputError.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "core/input_error.h"
#include "core/rgbd_frame.h"
#include "fuzz/byte_reader.h"
#include "recognition/cloud_io.h"
#include "recognition/recognizer.h"

namespace {

float DepthOf(std::uint16_t code) {
  switch (code) {
    case 0: return std::numeric_limits<float>::quiet_NaN();
    case 1: return 0.0f;
    case 2: return -0.5f;
    case 3: return std::numeric_limits<float>::infinity();
    case 4: return -std::numeric_limits<float>::infinity();
    case 5: return 1e30f;
    case 6: return 1e-30f;
    default: return static_cast<float>(code) * 0.001f;
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const cogrec::recognition::Recognizer recognizer;
  cogrec::fuzz::ByteReader in(data, size);
  cogrec::RgbdFrame frame;
  cogrec::CameraIntrinsics& K = frame.rgb_intrinsics;
  K.width = 1 + in.U8() % 128;
  K.height = 1 + in.U8() % 96;
  K.fx = K.fy = 10.0 + in.U16() * 0.01;
  K.cx = 0.5 * (K.width - 1);
  K.cy = 0.5 * (K.height - 1);
  frame.depth_intrinsics = K;
  const bool pose_known = (in.U8() & 1) != 0;
  const double camera_height_m = in.U8() * 0.01;
  const double tilt_rad = in.U8() * M_PI / 180.0;
  const int n = K.width * K.height;
  frame.depth_registered_m.resize(n);
  for (float& z : frame.depth_registered_m) z = DepthOf(in.U16());
  frame.rgb.resize(3 * n);
  for (std::uint8_t& c : frame.rgb) c = in.U8(128);

  std::optional<cogrec::RigidTransform> X_WC;
  if (pose_known) {
    // Looking along the world's +y, tilted down by tilt_rad; optical frame x right, y down.
    const Eigen::Vector3d x_C(1, 0, 0);
    const Eigen::Vector3d z_C(0, std::cos(tilt_rad), -std::sin(tilt_rad));
    cogrec::RigidTransform X = cogrec::RigidTransform::Identity();
    X.linear().col(0) = x_C;
    X.linear().col(1) = z_C.cross(x_C);
    X.linear().col(2) = z_C;
    X.translation() = Eigen::Vector3d(0, 0, camera_height_m);
    X_WC = X;
  }
  try {
    const cogrec::recognition::OrganizedCloud cloud = cogrec::recognition::CloudFromFrame(frame);
    recognizer.Recognize(cloud, X_WC, K);
  } catch (const cogrec::InputError&) {
  }
  return 0;
}
