// libFuzzer target: a frame directory as `cogrec recognize --frame` reads it (ReadFrameDir, then
// CloudFromFrame), seeded with fuzz/corpus/frame_dir (fuzz/make_seed_corpus.py). An input is a
// list of files, each
//   u8 file (index into kFiles, modulo), u8 kind, u32 length, then length bytes:
//   kind even: the bytes are the file as they are;
//   kind odd:  the bytes describe an image the harness writes as PNG, so that sizes, channels and
//              depths are what the fuzzer varies rather than PNG's checksums: u8 width, u8 height,
//              u8 type (8-bit 1 or 3 channels, 16-bit 1 or 3 channels), then the pixels.
// Bad input must end in InputError.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/input_error.h"
#include "frame_io/frame_dir.h"
#include "fuzz/byte_reader.h"
#include "fuzz/scratch_tree.h"
#include "recognition/cloud_io.h"

namespace {

const char* const kFiles[] = {"frame.json",    "rgb.png",    "depth.png",
                              "disparity_raw.png", "depth_raw.png", "labels.png"};
constexpr int kFileCount = sizeof(kFiles) / sizeof(kFiles[0]);
const int kImageTypes[] = {CV_8UC1, CV_8UC3, CV_16UC1, CV_16UC3};

void WriteImage(const char* name, const std::uint8_t* bytes, std::size_t n) {
  cogrec::fuzz::ByteReader in(bytes, n);
  const int width = in.U8(1) % 65;   // 0 is written as 1: PNG has no empty image
  const int height = in.U8(1) % 49;
  const int type = kImageTypes[in.U8() % 4];
  cv::Mat image(std::max(height, 1), std::max(width, 1), type, cv::Scalar::all(0));
  std::size_t got = 0;
  const std::uint8_t* pixels = in.Bytes(image.total() * image.elemSize(), &got);
  std::copy(pixels, pixels + got, image.data);
  // As PNG whatever the file's name (frame.json may be given an image too).
  std::vector<std::uint8_t> png;
  cv::imencode(".png", image, png);
  cogrec::fuzz::ScratchTree::Get().Write(name, png.data(), png.size());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  auto& tree = cogrec::fuzz::ScratchTree::Get();
  const std::filesystem::path& dir = tree.FreshInputDir();
  cogrec::fuzz::ByteReader in(data, size);
  for (int files = 0; in.left() > 0 && files < 16; ++files) {
    const char* name = kFiles[in.U8() % kFileCount];
    const bool image = in.U8() % 2 == 1;
    std::size_t got = 0;
    const std::uint8_t* bytes = in.Bytes(in.U32(), &got);
    if (image) {
      WriteImage(name, bytes, got);
    } else {
      tree.Write(name, bytes, got);
    }
  }
  try {
    std::vector<std::uint16_t> labels;
    nlohmann::json metadata;
    const cogrec::RgbdFrame frame = cogrec::ReadFrameDir(dir.string(), &labels, &metadata);
    cogrec::recognition::CloudFromFrame(frame);
  } catch (const cogrec::InputError&) {
  }
  return 0;
}
