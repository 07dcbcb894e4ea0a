#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "core/rgbd_frame.h"
#include "hw/kinect_registration.h"

namespace cogrec::hw {

struct FreenectCameraParams {
  // Which Kinect, in libfreenect's order (fakenect offers one, index 0).
  int device_index = 0;
  // A capture that gets no complete frame within this is a timeout [s].
  double capture_timeout_s = 2.0;
  // Registration parameters from this file (kinect_registration.json); empty: a fakenect replay
  // reads FAKENECT_PATH/kinect_registration.json, a live device its own zero plane data.
  std::string registration_file;
  // The RGB camera when the device's data is used (libfreenect does not report it) [px].
  CameraIntrinsics rgb_intrinsics;
  // The Kinect's tilt motor's range [deg].
  double tilt_min_deg = -27.0;
  double tilt_max_deg = 27.0;

  // Error names the field and the rule ("capture_timeout_s: must be positive").
  bool IsValid(std::string* error) const;
};

// One capture's result: a frame, or why there is none. A timeout or a lost device is an outcome
// of a capture, not an exception.
struct FreenectCapture {
  enum class Status { kFrame, kTimeout, kDeviceLost };
  Status status = Status::kTimeout;
  std::string message;
  // Valid when status is kFrame. X_WC and X_WD are identity (the camera does not know where it
  // is); rgb_time_s and depth_time_s are the images' host arrival times (as below).
  RgbdFrame frame;
  // Host arrival time of each stream [s, steady clock] and the device's own 32-bit timestamps.
  double rgb_time_s = 0.0, depth_time_s = 0.0;
  std::uint32_t rgb_device_timestamp = 0, depth_device_timestamp = 0;
  // Gravity in the depth optical frame D [m/s^2] from the accelerometer, last read before the
  // depth image arrived; nullopt until the device has reported one.
  std::optional<Eigen::Vector3d> gravity_D;
  // Frames discarded while waiting (invalid values, wrong size).
  int dropped_frames = 0;
};

// The Kinect v1 through libfreenect's asynchronous API (the synchronous wrapper crashes under
// Debian's fakenect). Streams RGB (FREENECT_VIDEO_RGB) and raw 11-bit depth (FREENECT_DEPTH_11BIT,
// the one mode fakenect replays) at 640 x 480 on its own event thread; Capture() converts the
// disparity to metres and registers it to the RGB camera with KinectRegistration.
class FreenectCamera {
 public:
  // Opens the device and starts both streams. Throws InputError when params are invalid, no
  // device is there, the registration file is bad, or the streams do not start.
  explicit FreenectCamera(const FreenectCameraParams& params = {});
  ~FreenectCamera();
  FreenectCamera(const FreenectCamera&) = delete;
  FreenectCamera& operator=(const FreenectCamera&) = delete;

  // The next RGB and depth images that both arrive after the previous capture's, converted;
  // kTimeout after params.capture_timeout_s, or after timeout_s [s] (positive) when given.
  FreenectCapture Capture();
  FreenectCapture Capture(double timeout_s);

  // Commands the tilt motor [deg, positive up]; InputError outside [tilt_min_deg, tilt_max_deg].
  // Returns once the command is sent (the motor then takes up to a second to settle).
  void SetTiltDegrees(double tilt_deg);
  // The motor's angle as last reported [deg]; nullopt before any report.
  std::optional<double> tilt_degrees() const;

  const KinectRegistration& registration() const;
  // Where the registration came from: "device", or the file's path.
  const std::string& registration_source() const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace cogrec::hw
