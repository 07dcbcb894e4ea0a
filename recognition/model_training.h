#pragma once

#include <array>
#include <span>
#include <string>

#include "recognition/feature_models.h"

namespace cogrec::recognition {

struct ModelTrainingParams {
  // Floors on the learned sigma of each geometric number, in its own units (order of
  // GeometricFeatures::AsArray()): about the Kinect's depth noise at 2 m and one 7 mm cell, so
  // that an object seen alike from every training view does not get an impossibly sharp model.
  std::array<double, GeometricFeatures::kCount> min_geometric_sigma = {
      0.008, 0.0015, 0.05, 0.008, 0.008, 0.008, 0.008, 0.0002, 0.05};
  // Descriptors kept in an object's SIFT bank, taken evenly over the training views.
  int max_sift_descriptors = 400;

  bool IsValid(std::string* error) const;
};

// Learns one object's likelihood models from the features measured on its training views
// (`cogrec train` renders them): a Gaussian per geometric number (sample mean, sample sigma
// floored), the colour clusters of the medoid view (the view whose clusters the other views match
// best) as references, and a SIFT bank of descriptors taken evenly from every view. Deterministic.
// Throws InputError when `samples` is empty or params are invalid.
ObjectModel FitObjectModel(const std::string& name, std::span<const CandidateFeatures> samples,
                           const ModelTrainingParams& params = {});

}  // namespace cogrec::recognition
