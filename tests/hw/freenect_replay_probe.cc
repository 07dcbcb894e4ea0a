// Runs under `fakenect DUMP freenect_replay_probe --frames N --out DIR [--timeout S]`: opens the
// Kinect through hw::FreenectCamera, captures up to N frames and writes what it got for
// freenect_replay_test to compare: DIR/captures.json and per frame k DIR/frame_k.depth_f32
// (registered depth [m], float32, NaN = none), DIR/frame_k.rgb and DIR/frame_k.raw_u16.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "core/input_error.h"
#include "hw/freenect_camera.h"

namespace {

template <typename T>
void WriteRaw(const std::filesystem::path& file, const std::vector<T>& data) {
  std::ofstream out(file, std::ios::binary);
  out.write(reinterpret_cast<const char*>(data.data()),
            static_cast<std::streamsize>(data.size() * sizeof(T)));
}

const char* StatusName(cogrec::hw::FreenectCapture::Status status) {
  switch (status) {
    case cogrec::hw::FreenectCapture::Status::kFrame: return "frame";
    case cogrec::hw::FreenectCapture::Status::kTimeout: return "timeout";
    case cogrec::hw::FreenectCapture::Status::kDeviceLost: return "device_lost";
  }
  return "?";
}

}  // namespace

int main(int argc, char** argv) {
  int frames = 1;
  double timeout_s = 2.0;
  std::filesystem::path out;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--frames")) frames = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--timeout")) timeout_s = std::atof(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--out")) out = argv[i + 1];
  }
  if (out.empty()) {
    std::fprintf(stderr, "usage: freenect_replay_probe --frames N --out DIR [--timeout S]\n");
    return 2;
  }
  std::filesystem::create_directories(out);
  nlohmann::json captures = nlohmann::json::array();
  try {
    cogrec::hw::FreenectCameraParams params;
    params.capture_timeout_s = timeout_s;
    cogrec::hw::FreenectCamera camera(params);
    for (int k = 0; k < frames; ++k) {
      const auto start = std::chrono::steady_clock::now();
      const cogrec::hw::FreenectCapture capture = camera.Capture();
      const double elapsed_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      nlohmann::json c = {{"status", StatusName(capture.status)},
                          {"message", capture.message},
                          {"elapsed_s", elapsed_s},
                          {"registration", camera.registration_source()}};
      if (capture.status == cogrec::hw::FreenectCapture::Status::kFrame) {
        const std::string name = "frame_" + std::to_string(k);
        WriteRaw(out / (name + ".depth_f32"), capture.frame.depth_registered_m);
        WriteRaw(out / (name + ".rgb"), capture.frame.rgb);
        WriteRaw(out / (name + ".raw_u16"), capture.frame.raw_disparity);
        c["depth_timestamp"] = capture.depth_device_timestamp;
        c["rgb_timestamp"] = capture.rgb_device_timestamp;
        c["stream_skew_s"] = capture.depth_time_s - capture.rgb_time_s;
        c["dropped_frames"] = capture.dropped_frames;
        if (capture.gravity_D) {
          c["gravity_D"] = {capture.gravity_D->x(), capture.gravity_D->y(),
                            capture.gravity_D->z()};
        }
      }
      captures.push_back(c);
      if (capture.status != cogrec::hw::FreenectCapture::Status::kFrame) break;
    }
  } catch (const cogrec::InputError& e) {
    captures.push_back({{"status", "error"}, {"message", e.what()}});
  }
  std::ofstream(out / "captures.json") << captures.dump(2) << "\n";
  return 0;
}
