#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

namespace cogrec::fuzz {

// Reads a fuzzer's input front to back; past the end every read gives zeros (or `fallback`), so
// that any input is a whole case. (Simpler to write seeds for than FuzzedDataProvider, which takes
// numbers from the back.) Little-endian.
class ByteReader {
 public:
  ByteReader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  std::size_t left() const { return size_ - offset_; }
  std::uint8_t U8(std::uint8_t fallback = 0) {
    return offset_ < size_ ? data_[offset_++] : fallback;
  }
  std::uint16_t U16(std::uint16_t fallback = 0) {
    if (left() < 2) return fallback;
    const std::uint16_t v = static_cast<std::uint16_t>(data_[offset_] | data_[offset_ + 1] << 8);
    offset_ += 2;
    return v;
  }
  std::uint32_t U32(std::uint32_t fallback = 0) {
    if (left() < 4) return fallback;
    std::uint32_t v = 0;
    for (int k = 3; k >= 0; --k) v = v << 8 | data_[offset_ + k];
    offset_ += 4;
    return v;
  }
  // Up to n bytes (fewer at the end).
  const std::uint8_t* Bytes(std::size_t n, std::size_t* got) {
    *got = n < left() ? n : left();
    const std::uint8_t* p = data_ + offset_;
    offset_ += *got;
    return p;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t offset_ = 0;
};

}  // namespace cogrec::fuzz
