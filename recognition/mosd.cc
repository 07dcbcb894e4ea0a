#include "recognition/mosd.h"

#include <cstdlib>

namespace cogrec::recognition {

std::string MosdCategory(const std::string& stem) {
  auto number_after = [&](const std::string& prefix, int* n) {
    if (stem.rfind(prefix, 0) != 0 || stem.size() == prefix.size()) return false;
    for (std::size_t k = prefix.size(); k < stem.size(); ++k) {
      if (stem[k] < '0' || stem[k] > '9') return false;
    }
    *n = std::atoi(stem.c_str() + prefix.size());
    return true;
  };
  int n = 0;
  if (number_after("learn", &n)) {
    if (n <= 16) return "boxes";
    if (n <= 24) return "stacked boxes";
    if (n <= 32) return "occluded objects";
    if (n <= 44) return "cylindric objects";
  } else if (number_after("test", &n)) {
    if (n <= 15) return "boxes";
    if (n <= 23) return "stacked boxes";
    if (n <= 30) return "occluded objects";
    if (n <= 42) return "cylindric objects";
    if (n <= 54) return "mixed";
    if (n <= 65) return "complex";
  }
  return "other";
}

std::vector<int> MosdObjectOfPixel(const std::vector<std::uint32_t>& labels) {
  std::vector<int> object(labels.size(), 0);
  for (std::size_t i = 0; i < labels.size(); ++i) {
    if (labels[i] >= 20) object[i] = static_cast<int>(labels[i] / 10);
  }
  return object;
}

}  // namespace cogrec::recognition
