#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace cogrec::recognition {

// The conventions of the mOSD tabletop scenes (Richtsfeld et al., IROS 2012, as redistributed by
// PCL): a `label` field per pixel, 0 = no reading, 1..9 = table, 10 k .. 10 k + 9 = object k - 1
// (an object split by occlusion has parts with different last digits).

// The scene category of an mOSD file by its stem ("learn17" -> "stacked boxes", "test55" ->
// "complex"), from the dataset's README; "other" for names outside it.
std::string MosdCategory(const std::string& stem);

// Per pixel the object id (label / 10 for labels >= 20, parts joined), 0 for none and the table.
std::vector<int> MosdObjectOfPixel(const std::vector<std::uint32_t>& labels);

}  // namespace cogrec::recognition
