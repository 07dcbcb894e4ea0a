#pragma once

#include <array>
#include <string>

#include "recognition/cloud_io.h"
#include "recognition/colour_features.h"
#include "recognition/occlusion_boundary.h"
#include "recognition/segmentation.h"
#include "recognition/sensor_model.h"

namespace cogrec::recognition {

// Adaptive confidence (paper section 2.4, issue 3 item 8): the environment is measured from the
// frame (light, the object's colour separation, its distance and the depth noise there) and each
// feature's likelihood is moved toward 0.5 by its expected reliability, so that in dim light the
// geometric features carry the decision and at long range the photometric ones do.

// The sensor model (noise, quantisation) is recognition/sensor_model.h.

struct AdaptiveConfidenceParams {
  // False: the environment is still measured and reported, but every feature keeps confidence 1
  // from it (occlusion alone scales the likelihoods, as before item 8).
  bool enabled = true;
  // Scene radiance (mean linear luma / estimated gain) that counts as illumination 1: the
  // worlds/homemate_room.yaml room seen across its first table at its file's lights. The
  // measurement is then about the factor on the world's lights (docs/recognition.md).
  double reference_radiance = 0.51;
  // Rows of the image sampled for the noise estimate (every n-th) [rows].
  int noise_row_stride = 2;
  // Photometric (colour, SIFT) confidence from light: 0 at or below dark_illumination, rising
  // linearly to 1 at full_illumination (illumination units, 0..1). Measured on rendered views no
  // test scores (264 a light, the build's training with light 1 and 0.25 views and colour
  // exemplars): colour and SIFT still carry the decision at light 0.03, and every ramp that pulls
  // them toward 0.5 above it lost views at posterior >= 0.9 and gained no right answer (full at
  // 0.1: 128 instead of 164 at light 0.06; at 0.3: 127 instead of 191 at light 0.15), while no
  // light from 1 down to 0.03 gave a wrong match at posterior >= 0.9. So the ramp ends at 0.03,
  // the darkest light measured (docs/recognition.md, "Adaptive confidence").
  double dark_illumination = 0.0;
  double full_illumination = 0.03;
  // A pixel's colour class (chromatic or achromatic, ColourFeatureParams thresholds) is stable
  // when its saturation and value lie this many noise sigmas from the thresholds [sigma].
  double colour_stable_sigmas = 2.0;
  // Colour confidence from separation: the share of stable pixels at which it reaches 1, falling
  // linearly to 0 at no stable pixel. Low for the same reason: 0.7 lost posteriors in normal
  // and dim light alike.
  double full_colour_separation = 0.1;
  // Geometric confidence 1 / (1 + (excess / half_noise_cells)^2), excess = max(0, sigma_z /
  // cell size - free_noise_cells): the cell means average out noise under a cell (sigma_z reaches
  // one 5 mm cell at 1.8 m), and points spill into the neighbouring cells beyond [cells]. Any
  // pull toward 0.5, however small, doubles a rival's floored likelihood, hence the free zone;
  // half a cell lost views at 1.5 m on the same measurement, one cell lost none.
  double geometric_free_noise_cells = 1.0;
  double geometric_half_noise_cells = 1.5;

  bool IsValid(std::string* error) const;
};

// What one frame says about the light.
struct FrameEnvironment {
  // Auto-exposure gain estimated from the image noise (NaN-free; 1 when too few flat pixels).
  double gain = 1.0;
  // Mean linear luma of the image, 0..1.
  double mean_level = 0.0;
  // mean_level / gain / reference_radiance, clamped to [0, 1]: 0 dark .. 1 well lit.
  double illumination = 1.0;
  // Horizontal pixel pairs the noise estimate used.
  int noise_pairs = 0;
};

// The gain comes from the pixel-to-pixel variation: pairs of horizontal neighbours (clipped codes
// left out) are binned by their linear level; per bin the robust noise sigma (median absolute
// difference) less the shot and quantisation parts gives (read g)^2; the bins' weighted median is
// taken. Flat surfaces (table top, walls, floor) dominate a room image, so texture and edges stay
// in the tails. Throws InputError when sensor or params are invalid.
FrameEnvironment MeasureFrameEnvironment(const OrganizedCloud& cloud,
                                         const SensorModelParams& sensor = {},
                                         const AdaptiveConfidenceParams& params = {});

// What the frame says about one object.
struct ObjectEnvironment {
  double distance_m = 0.0;     // median range (optical z) of its pixels
  double depth_noise_m = 0.0;  // sigma_z at distance_m
  // Mean HSV saturation of its pixels, 0..1 (its colour contrast).
  double mean_saturation = 0.0;
  // Share of its pixels whose colour class the image noise cannot flip, 0..1.
  double colour_separation = 1.0;
};

ObjectEnvironment MeasureObjectEnvironment(const OrganizedCloud& cloud,
                                           const ObjectSegment& segment,
                                           const FrameEnvironment& frame,
                                           const SensorModelParams& sensor = {},
                                           const AdaptiveConfidenceParams& params = {},
                                           const ColourFeatureParams& colour = {});

// Confidence in [0, 1] of each Feature (index = static_cast<int>(Feature)) from the environment:
//   geometric rows  1 / (1 + (max(0, sigma_z / cell_size_m - free) / half_noise_cells)^2)
//   SIFT            light = clamp((I - dark) / (full - dark), 0, 1)
//   colour          light * clamp(colour_separation / full_colour_separation, 0, 1)
// All 1 when params.enabled is false. cell_size_m: the octree's [m/cell].
std::array<double, kFeatureCount> EnvironmentConfidence(const FrameEnvironment& frame,
                                                        const ObjectEnvironment& object,
                                                        double cell_size_m,
                                                        const AdaptiveConfidenceParams& params = {});

}  // namespace cogrec::recognition
