#include "hw/freenect_camera.h"

#include <dlfcn.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <condition_variable>
#include <cstddef>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <thread>
#include <vector>

#include <libfreenect.h>
#include <libfreenect_registration.h>

#include "core/input_error.h"
#include "hw/fakenect_dump.h"

namespace cogrec::hw {
namespace {

using Clock = std::chrono::steady_clock;

static_assert(sizeof(freenect_raw_tilt_state) == kTiltStateBytes &&
                  offsetof(freenect_raw_tilt_state, tilt_angle) == 6 &&
                  offsetof(freenect_raw_tilt_state, tilt_status) == 8,
              "fakenect_dump.cc writes the accelerometer dump in this layout");

constexpr std::size_t kPixels = std::size_t{kFakenectWidth} * kFakenectHeight;
// libusb's LIBUSB_ERROR_NO_DEVICE, which freenect_process_events passes on when unplugged.
constexpr int kNoDevice = -4;
constexpr std::uint16_t kMaxRaw = RgbdFrame::kNoDisparity;

double SecondsOf(Clock::time_point t) {
  return std::chrono::duration<double>(t.time_since_epoch()).count();
}

// One stream's newest image, as the event thread last received it.
template <typename T>
struct StreamSlot {
  std::vector<T> data;
  std::uint64_t sequence = 0;  // images received so far
  std::uint32_t device_timestamp = 0;
  Clock::time_point arrival;
};

}  // namespace

bool FreenectCameraParams::IsValid(std::string* error) const {
  if (device_index < 0) {
    *error = "device_index: must be 0 or more";
    return false;
  }
  if (!(capture_timeout_s > 0.0)) {
    *error = "capture_timeout_s: must be positive";
    return false;
  }
  if (!(tilt_min_deg < tilt_max_deg) || tilt_min_deg < -31.0 || tilt_max_deg > 31.0) {
    *error = "tilt_min_deg, tilt_max_deg: must be min < max within [-31, 31] deg";
    return false;
  }
  return true;
}

class FreenectCamera::Impl {
 public:
  explicit Impl(const FreenectCameraParams& params);
  ~Impl();

  FreenectCapture Capture(double timeout_s);
  void SetTiltDegrees(double tilt_deg);
  std::optional<double> tilt_degrees() const;

  FreenectCameraParams params_;
  KinectRegistration registration_;
  std::string registration_source_;

 private:
  void Open();
  void LoadRegistration();
  void EventLoop();
  void ReadTiltState();
  static void OnDepth(freenect_device* dev, void* data, std::uint32_t timestamp);
  static void OnVideo(freenect_device* dev, void* data, std::uint32_t timestamp);

  freenect_context* context_ = nullptr;
  freenect_device* device_ = nullptr;
  std::thread event_thread_;
  std::atomic<bool> stop_{false};

  mutable std::mutex mutex_;
  std::condition_variable arrived_;
  StreamSlot<std::uint16_t> depth_;
  StreamSlot<std::uint8_t> rgb_;
  std::uint64_t consumed_depth_ = 0, consumed_rgb_ = 0;
  int dropped_ = 0;
  std::optional<Eigen::Vector3d> gravity_D_;
  std::optional<Eigen::Vector3d> depth_gravity_D_;  // gravity_D_ when the depth image arrived
  std::optional<double> tilt_deg_;
  std::optional<double> tilt_command_deg_;
  bool lost_ = false;
  int last_error_ = 0;
  std::optional<Clock::time_point> failing_since_;
};

FreenectCamera::Impl::Impl(const FreenectCameraParams& params) : params_(params) {
  std::string error;
  if (!params_.IsValid(&error)) throw InputError("freenect camera: " + error);
  depth_.data.resize(kPixels);
  rgb_.data.resize(3 * kPixels);
  Open();
  try {
    LoadRegistration();
  } catch (...) {
    freenect_close_device(device_);
    freenect_shutdown(context_);
    throw;
  }
  event_thread_ = std::thread([this] { EventLoop(); });
}

FreenectCamera::Impl::~Impl() {
  stop_ = true;
  if (event_thread_.joinable()) event_thread_.join();
  freenect_stop_depth(device_);
  freenect_stop_video(device_);
  freenect_close_device(device_);
  freenect_shutdown(context_);
}

void FreenectCamera::Impl::Open() {
  if (freenect_init(&context_, nullptr) < 0) {
    throw InputError("libfreenect: cannot start (libusb could not be initialised)");
  }
  freenect_set_log_level(context_, FREENECT_LOG_ERROR);
  freenect_select_subdevices(context_, static_cast<freenect_device_flags>(
                                           FREENECT_DEVICE_MOTOR | FREENECT_DEVICE_CAMERA));
  const int devices = freenect_num_devices(context_);
  std::string why;
  if (devices <= params_.device_index) {
    why = "no Kinect at index " + std::to_string(params_.device_index) + " (" +
          std::to_string(std::max(devices, 0)) +
          " found); check the USB and power cables and the udev rule (docs/hardware.md)";
  } else if (freenect_open_device(context_, &device_, params_.device_index) < 0) {
    why = "cannot open Kinect " + std::to_string(params_.device_index) +
          " (in use by another program, or no permission: see the udev rule in docs/hardware.md)";
  } else {
    freenect_set_user(device_, this);
    freenect_set_depth_callback(device_, &Impl::OnDepth);
    freenect_set_video_callback(device_, &Impl::OnVideo);
    // 11-bit disparity: the one depth mode Debian's fakenect replays (mm and registered abort).
    if (freenect_set_video_mode(device_, freenect_find_video_mode(FREENECT_RESOLUTION_MEDIUM,
                                                                  FREENECT_VIDEO_RGB)) < 0 ||
        freenect_set_depth_mode(device_, freenect_find_depth_mode(FREENECT_RESOLUTION_MEDIUM,
                                                                  FREENECT_DEPTH_11BIT)) < 0 ||
        freenect_start_depth(device_) < 0 || freenect_start_video(device_) < 0) {
      why = "Kinect " + std::to_string(params_.device_index) + ": cannot start the RGB and depth "
            "streams";
      freenect_close_device(device_);
    } else {
      return;
    }
  }
  freenect_shutdown(context_);
  throw InputError("libfreenect: " + why);
}

void FreenectCamera::Impl::LoadRegistration() {
  std::string file = params_.registration_file;
  if (file.empty()) {
    if (const char* dump = std::getenv("FAKENECT_PATH")) {
      file = (std::filesystem::path(dump) / "kinect_registration.json").string();
    }
  }
  if (!file.empty()) {
    registration_ = ReadKinectRegistration(file);
    registration_source_ = file;
    return;
  }
  // Looked up at run time: fakenect's libfreenect has no freenect_copy_registration, and a
  // direct call would fail to resolve under it.
  using CopyFn = freenect_registration (*)(freenect_device*);
  using DestroyFn = int (*)(freenect_registration*);
  auto copy = reinterpret_cast<CopyFn>(dlsym(RTLD_DEFAULT, "freenect_copy_registration"));
  auto destroy = reinterpret_cast<DestroyFn>(dlsym(RTLD_DEFAULT, "freenect_destroy_registration"));
  if (copy == nullptr || destroy == nullptr) {
    throw InputError("libfreenect: this libfreenect has no registration data (a fakenect "
                     "replay?); set FAKENECT_PATH to a dump with kinect_registration.json or "
                     "pass a registration file");
  }
  freenect_registration reg = copy(device_);
  KinectZeroPlane zero_plane;
  zero_plane.dcmos_emitter_dist_cm = reg.zero_plane_info.dcmos_emitter_dist;
  zero_plane.dcmos_rcmos_dist_cm = reg.zero_plane_info.dcmos_rcmos_dist;
  zero_plane.reference_distance_mm = reg.zero_plane_info.reference_distance;
  zero_plane.reference_pixel_size_mm = reg.zero_plane_info.reference_pixel_size;
  zero_plane.const_shift = reg.const_shift;
  destroy(&reg);
  registration_ = KinectRegistrationFromZeroPlane(zero_plane, params_.rgb_intrinsics);
  std::string error;
  if (!registration_.IsValid(&error)) {
    throw InputError("Kinect " + std::to_string(params_.device_index) +
                     ": implausible registration data from the device: " + error);
  }
  registration_source_ = "device";
}

void FreenectCamera::Impl::OnDepth(freenect_device* dev, void* data, std::uint32_t timestamp) {
  auto* self = static_cast<Impl*>(freenect_get_user(dev));
  const auto* raw = static_cast<const std::uint16_t*>(data);
  // 11-bit values only: anything above 2047 is a corrupt transfer; wait for the next image.
  const bool valid = std::all_of(raw, raw + kPixels, [](std::uint16_t d) { return d <= kMaxRaw; });
  std::lock_guard<std::mutex> lock(self->mutex_);
  if (!valid) {
    ++self->dropped_;
    return;
  }
  std::copy(raw, raw + kPixels, self->depth_.data.begin());
  ++self->depth_.sequence;
  self->depth_.device_timestamp = timestamp;
  self->depth_.arrival = Clock::now();
  self->depth_gravity_D_ = self->gravity_D_;
  self->arrived_.notify_all();
}

void FreenectCamera::Impl::OnVideo(freenect_device* dev, void* data, std::uint32_t timestamp) {
  auto* self = static_cast<Impl*>(freenect_get_user(dev));
  const auto* rgb = static_cast<const std::uint8_t*>(data);
  std::lock_guard<std::mutex> lock(self->mutex_);
  std::copy(rgb, rgb + 3 * kPixels, self->rgb_.data.begin());
  ++self->rgb_.sequence;
  self->rgb_.device_timestamp = timestamp;
  self->rgb_.arrival = Clock::now();
  self->arrived_.notify_all();
}

void FreenectCamera::Impl::ReadTiltState() {
  freenect_raw_tilt_state* state = freenect_get_tilt_state(device_);
  if (state == nullptr) return;
  double ax = 0.0, ay = 0.0, az = 0.0;
  freenect_get_mks_accel(state, &ax, &ay, &az);
  const double tilt = freenect_get_tilt_degs(state);
  std::lock_guard<std::mutex> lock(mutex_);
  // An all-zero state is "nothing reported yet" (fakenect before its first 'a' line).
  if (ax != 0.0 || ay != 0.0 || az != 0.0) gravity_D_ = GravityDFromAccel({ax, ay, az});
  if (gravity_D_) tilt_deg_ = tilt;
}

// Every libfreenect call after the start runs here, so the library is used from one thread.
void FreenectCamera::Impl::EventLoop() {
  auto last_tilt_read = Clock::now() - std::chrono::seconds(1);
  auto backoff = std::chrono::milliseconds(0);
  while (!stop_) {
    std::optional<double> command;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      command.swap(tilt_command_deg_);
    }
    if (command) freenect_set_tilt_degs(device_, *command);
    timeval timeout{0, 100000};
    const int rc = freenect_process_events_timeout(context_, &timeout);
    const auto now = Clock::now();
    if (now - last_tilt_read > std::chrono::milliseconds(100)) {
      freenect_update_tilt_state(device_);
      last_tilt_read = now;
    }
    ReadTiltState();
    if (rc >= 0) {
      backoff = std::chrono::milliseconds(0);
      std::lock_guard<std::mutex> lock(mutex_);
      failing_since_.reset();
      continue;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      last_error_ = rc;
      if (!failing_since_) failing_since_ = now;
      if (rc == kNoDevice) lost_ = true;
      arrived_.notify_all();
    }
    if (rc == kNoDevice) return;
    // A failing event loop (a replay at its end, a USB error) is retried, more slowly each time.
    backoff = std::min(backoff + std::chrono::milliseconds(20), std::chrono::milliseconds(200));
    std::this_thread::sleep_for(backoff);
  }
}

FreenectCapture FreenectCamera::Impl::Capture(double timeout_s) {
  FreenectCapture capture;
  const auto start = Clock::now();
  const auto deadline = start + std::chrono::duration_cast<Clock::duration>(
                                    std::chrono::duration<double>(timeout_s));
  const int dropped_before = [&] {
    std::lock_guard<std::mutex> lock(mutex_);
    return dropped_;
  }();
  std::vector<std::uint16_t> raw;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    const bool ready = arrived_.wait_until(lock, deadline, [&] {
      return lost_ || (depth_.sequence > consumed_depth_ && rgb_.sequence > consumed_rgb_);
    });
    capture.dropped_frames = dropped_ - dropped_before;
    if (lost_) {
      capture.status = FreenectCapture::Status::kDeviceLost;
      capture.message = "Kinect " + std::to_string(params_.device_index) +
                        ": device lost (unplugged?); libfreenect's event loop stopped";
      return capture;
    }
    if (!ready) {
      capture.status = FreenectCapture::Status::kTimeout;
      char text[256];
      std::snprintf(text, sizeof(text),
                    "Kinect %d: no complete RGB-D frame within %.1f s (%s since the last one)",
                    params_.device_index, timeout_s,
                    depth_.sequence > consumed_depth_ ? "no new RGB image" : "no new depth image");
      capture.message = text;
      if (failing_since_) {
        capture.message += "; libfreenect's event loop fails with error " +
                           std::to_string(last_error_) + " (a replay at its end, or a USB fault)";
      }
      return capture;
    }
    consumed_depth_ = depth_.sequence;
    consumed_rgb_ = rgb_.sequence;
    raw = depth_.data;
    capture.frame.rgb = rgb_.data;
    capture.depth_time_s = SecondsOf(depth_.arrival);
    capture.rgb_time_s = SecondsOf(rgb_.arrival);
    capture.depth_device_timestamp = depth_.device_timestamp;
    capture.rgb_device_timestamp = rgb_.device_timestamp;
    capture.gravity_D = depth_gravity_D_;
  }
  RgbdFrame& frame = capture.frame;
  frame.rgb_intrinsics = registration_.rgb;
  frame.depth_intrinsics = registration_.depth;
  DepthFromDisparity(registration_, raw, &frame.depth_raw_m);
  RegisterDepthToRgb(registration_, frame.depth_raw_m, &frame.depth_registered_m);
  frame.raw_disparity = std::move(raw);
  frame.rgb_time_s = capture.rgb_time_s;
  frame.depth_time_s = capture.depth_time_s;
  capture.status = FreenectCapture::Status::kFrame;
  return capture;
}

void FreenectCamera::Impl::SetTiltDegrees(double tilt_deg) {
  if (!(tilt_deg >= params_.tilt_min_deg && tilt_deg <= params_.tilt_max_deg)) {
    char text[160];
    std::snprintf(text, sizeof(text),
                  "Kinect tilt %.1f deg: outside the motor's range [%.1f, %.1f] deg", tilt_deg,
                  params_.tilt_min_deg, params_.tilt_max_deg);
    throw InputError(text);
  }
  std::lock_guard<std::mutex> lock(mutex_);
  tilt_command_deg_ = tilt_deg;
}

std::optional<double> FreenectCamera::Impl::tilt_degrees() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return tilt_deg_;
}

FreenectCamera::FreenectCamera(const FreenectCameraParams& params)
    : impl_(std::make_unique<Impl>(params)) {}
FreenectCamera::~FreenectCamera() = default;
FreenectCapture FreenectCamera::Capture() {
  return impl_->Capture(impl_->params_.capture_timeout_s);
}
FreenectCapture FreenectCamera::Capture(double timeout_s) {
  COGREC_CHECK(timeout_s > 0.0, "FreenectCamera::Capture: timeout_s must be positive");
  return impl_->Capture(timeout_s);
}
void FreenectCamera::SetTiltDegrees(double tilt_deg) { impl_->SetTiltDegrees(tilt_deg); }
std::optional<double> FreenectCamera::tilt_degrees() const { return impl_->tilt_degrees(); }
const KinectRegistration& FreenectCamera::registration() const { return impl_->registration_; }
const std::string& FreenectCamera::registration_source() const {
  return impl_->registration_source_;
}

}  // namespace cogrec::hw
