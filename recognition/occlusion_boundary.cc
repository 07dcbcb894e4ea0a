#include "recognition/occlusion_boundary.h"

#include <algorithm>
#include <cmath>

#include "core/input_error.h"
#include "recognition/geometric_features.h"

namespace cogrec::recognition {
namespace {

// The image side a direction (du, dv) points to; v grows downward.
ImageSide SideOf(const Eigen::Vector2d& direction) {
  if (std::abs(direction.x()) >= std::abs(direction.y())) {
    return direction.x() < 0.0 ? ImageSide::kLeft : ImageSide::kRight;
  }
  return direction.y() < 0.0 ? ImageSide::kTop : ImageSide::kBottom;
}

struct CellEvidence {
  bool silhouette = false;
  Eigen::Vector2d outward = Eigen::Vector2d::Zero();  // toward pixels outside the mask
  Eigen::Vector2d toward_occluder = Eigen::Vector2d::Zero();
  bool boundary = false;
  OcclusionBoundaryCell best;  // the hit with the smallest d1
};

// Per pixel of the cloud: the id of the segment that holds it (0: none; `segment`'s own pixels
// are its), and for `segment`'s pixels the octree cell each lies in (-1 elsewhere).
struct PixelOwners {
  std::vector<int> owner, cell_of;
};

PixelOwners OwnersOf(const OrganizedCloud& cloud, const Octree& octree,
                     const ObjectSegment& segment, const std::vector<ObjectSegment>& segments) {
  PixelOwners owners;
  owners.owner.assign(cloud.size(), 0);
  for (const ObjectSegment& other : segments) {
    for (int i : other.pixels) owners.owner[i] = other.id;
  }
  owners.cell_of.assign(cloud.size(), -1);
  for (int c : segment.cells) {
    for (int i : octree.CellPixels(c)) owners.cell_of[i] = c;
  }
  for (int i : segment.pixels) owners.owner[i] = segment.id;
  return owners;
}

// From each silhouette pixel of `segment` (one with a 4-neighbour outside its mask), a walk of up
// to search_radius_px measured pixels in each of 8 directions, to the first pixel of another
// surface that lies on the line of sight in front of it: what each of the segment's cells (by its
// index in segment.cells) shows of an occlusion boundary.
std::vector<CellEvidence> WalkSilhouette(const OrganizedCloud& cloud,
                                         const CameraIntrinsics& intrinsics,
                                         const Context& context, const Octree& octree,
                                         const ObjectSegment& segment, const PixelOwners& owners,
                                         const OcclusionParams& params) {
  const int W = cloud.width, H = cloud.height;
  const double cell_size = octree.params().cell_size_m;
  const double support_band_m = params.support_band_cells * cell_size;
  const std::vector<int>& owner = owners.owner;
  std::vector<CellEvidence> evidence(segment.cells.size());
  std::vector<int> slot_of(octree.cell_count(), -1);
  for (std::size_t k = 0; k < segment.cells.size(); ++k) slot_of[segment.cells[k]] = k;

  auto inside = [&](int u, int v) { return u >= 0 && v >= 0 && u < W && v < H; };
  auto in_mask = [&](int u, int v) { return inside(u, v) && owner[v * W + u] == segment.id; };
  // Edge pixels of a segment often fall outside its cells: look around the occluding pixel too.
  auto occluder_of = [&](int uq, int vq) {
    for (int r = 0; r <= 2; ++r) {
      for (int dv = -r; dv <= r; ++dv) {
        for (int du = -r; du <= r; ++du) {
          if (!inside(uq + du, vq + dv)) continue;
          const int id = owner[(vq + dv) * W + uq + du];
          if (id != 0 && id != segment.id) return id;
        }
      }
    }
    return 0;
  };
  constexpr int kDirections[8][2] = {{-1, 0}, {1, 0}, {0, -1}, {0, 1},
                                     {-1, -1}, {1, -1}, {-1, 1}, {1, 1}};
  for (int i : segment.pixels) {
    const int u = i % W, v = i / W;
    if (in_mask(u - 1, v) && in_mask(u + 1, v) && in_mask(u, v - 1) && in_mask(u, v + 1)) continue;
    const int c = owners.cell_of[i];
    if (c < 0) continue;
    CellEvidence& e = evidence[slot_of[c]];
    e.silhouette = true;
    const Eigen::Vector3d b_C = octree.cell(c).mean_C.cast<double>();
    const double b_range = b_C.norm();
    const double noise_gap_m = params.noise_gap_at_1m_m * b_range * b_range;
    for (const auto& d : kDirections) {
      const Eigen::Vector2d direction(d[0], d[1]);
      if (!in_mask(u + d[0], v + d[1])) e.outward += direction;
      int measured = 0, unknown = 0, last_unknown = -1;
      for (int step = 1; measured < params.search_radius_px; ++step) {
        const int uu = u + step * d[0], vv = v + step * d[1];
        if (!inside(uu, vv) || owner[vv * W + uu] == segment.id) break;
        const int q = vv * W + uu;
        if (!cloud.IsValid(q)) {
          if (++unknown > params.max_unknown_gap_px) break;
          last_unknown = q;
          continue;
        }
        ++measured;
        const Eigen::Vector3d f_C = cloud.p_C[q].cast<double>();
        if (context.HeightOf(f_C) < support_band_m) continue;
        // Across unknown pixels the object is assumed to go on at b's range.
        Eigen::Vector3d reference_C = b_C;
        if (last_unknown >= 0) {
          reference_C = intrinsics.Unproject(last_unknown % W, last_unknown / W, 1.0).normalized() *
                        b_range;
        }
        const LineOfSight los = MeasureLineOfSight(reference_C, f_C);
        if (!IsOcclusionBoundary(los, cell_size) || los.d2_m < noise_gap_m) continue;
        e.toward_occluder += direction;
        if (!e.boundary || los.d1_m < e.best.d1_m) {
          e.best.occluder_C = f_C;
          e.best.d1_m = los.d1_m;
          e.best.d2_m = los.d2_m;
          e.best.occluder_segment_id = occluder_of(uu, vv);
        }
        e.boundary = true;
        break;
      }
    }
  }
  return evidence;
}

// The boundary cells and the summary by image side and layer, from each cell's evidence; the
// layers are thirds of `top_height`.
SegmentOcclusion Summarize(const Context& context, const Octree& octree,
                           const ObjectSegment& segment, const std::vector<CellEvidence>& evidence,
                           double top_height) {
  SegmentOcclusion out;
  OcclusionSummary& summary = out.summary;
  std::array<int, kImageSideCount> side_cells{}, side_hits{};
  std::array<int, kLayerCount> layer_cells{}, layer_hits{};
  for (std::size_t k = 0; k < segment.cells.size(); ++k) {
    const CellEvidence& e = evidence[k];
    if (!e.silhouette) continue;
    const int c = segment.cells[k];
    const Eigen::Vector3d p_C = octree.cell(c).mean_C.cast<double>();
    const double height = context.HeightOf(p_C);
    Layer layer = Layer::kMiddle;
    if (height >= top_height * 2.0 / 3.0) layer = Layer::kTop;
    else if (height < top_height / 3.0) layer = Layer::kBottom;
    const ImageSide side = SideOf(e.boundary ? e.toward_occluder : e.outward);
    ++summary.silhouette_cell_count;
    ++side_cells[static_cast<int>(side)];
    ++layer_cells[static_cast<int>(layer)];
    if (!e.boundary) continue;
    ++side_hits[static_cast<int>(side)];
    ++layer_hits[static_cast<int>(layer)];
    OcclusionBoundaryCell obc = e.best;
    obc.cell = c;
    obc.p_C = p_C;
    obc.side = side;
    obc.layer = layer;
    obc.height_m = height;
    out.cells.push_back(obc);
  }
  summary.boundary_cell_count = static_cast<int>(out.cells.size());
  for (int s = 0; s < kImageSideCount; ++s) {
    summary.side_fraction[s] = side_cells[s] > 0 ? double(side_hits[s]) / side_cells[s] : 0.0;
  }
  for (int l = 0; l < kLayerCount; ++l) {
    summary.layer_fraction[l] = layer_cells[l] > 0 ? double(layer_hits[l]) / layer_cells[l] : 0.0;
  }
  summary.top_occluded = side_hits[static_cast<int>(ImageSide::kTop)] > 0;
  summary.bottom_occluded = side_hits[static_cast<int>(ImageSide::kBottom)] > 0;
  summary.occluded_fraction = summary.silhouette_cell_count > 0
                                  ? double(summary.boundary_cell_count) /
                                        summary.silhouette_cell_count
                                  : 0.0;
  return out;
}

}  // namespace

bool OcclusionParams::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (search_radius_px < 1 || search_radius_px > 32) {
    return fail("search_radius_px: must be in [1, 32] px");
  }
  if (max_unknown_gap_px < 0 || max_unknown_gap_px > 64) {
    return fail("max_unknown_gap_px: must be in [0, 64] px");
  }
  if (!(noise_gap_at_1m_m >= 0.0 && noise_gap_at_1m_m <= 0.1)) {
    return fail("noise_gap_at_1m_m: must be in [0, 0.1] m");
  }
  if (!(support_band_cells >= 0.0 && support_band_cells <= 20.0)) {
    return fail("support_band_cells: must be in [0, 20] cells");
  }
  return true;
}

LineOfSight MeasureLineOfSight(const Eigen::Vector3d& b_C, const Eigen::Vector3d& f_C) {
  LineOfSight los;
  const double range = b_C.norm();
  if (range <= 0.0) return los;
  const Eigen::Vector3d ray = b_C / range;
  const double along = f_C.dot(ray);
  los.d1_m = (f_C - along * ray).norm();
  los.d2_m = (f_C - b_C).norm();
  los.nearer = along > 0.0 && along < range;
  return los;
}

bool IsOcclusionBoundary(const LineOfSight& los, double cell_size_m) {
  return los.nearer && los.d1_m <= std::sqrt(2.0) * cell_size_m && los.d2_m >= 2.0 * cell_size_m;
}

std::string_view ToString(ImageSide side) {
  switch (side) {
    case ImageSide::kLeft: return "left";
    case ImageSide::kRight: return "right";
    case ImageSide::kTop: return "top";
    case ImageSide::kBottom: return "bottom";
  }
  return "?";
}

std::string_view ToString(Layer layer) {
  switch (layer) {
    case Layer::kBottom: return "bottom";
    case Layer::kMiddle: return "middle";
    case Layer::kTop: return "top";
  }
  return "?";
}

std::string_view ToString(Feature feature) {
  switch (feature) {
    case Feature::kHeight: return "height";
    case Feature::kTopArea: return "top_area";
    case Feature::kCircleSurface: return "circle_surface";
    case Feature::kTopWidth: return "top_width";
    case Feature::kTopLength: return "top_length";
    case Feature::kBodyTopWidth: return "body_top_width";
    case Feature::kBodyMiddleWidth: return "body_middle_width";
    case Feature::kVolume: return "volume";
    case Feature::kTopConcaveIndex: return "top_concave_index";
    case Feature::kColour: return "colour";
    case Feature::kSift: return "sift";
  }
  return "?";
}

SegmentOcclusion FindOcclusionBoundary(const OrganizedCloud& cloud,
                                       const CameraIntrinsics& intrinsics, const Context& context,
                                       const Octree& octree, const ObjectSegment& segment,
                                       const std::vector<ObjectSegment>& segments,
                                       const OcclusionParams& params) {
  std::string error;
  if (!params.IsValid(&error)) throw InputError("OcclusionParams: " + error);
  const PixelOwners owners = OwnersOf(cloud, octree, segment, segments);
  const std::vector<CellEvidence> evidence =
      WalkSilhouette(cloud, intrinsics, context, octree, segment, owners, params);
  // The top as the geometric features take it, so that a stray cell above a rim does not set it.
  return Summarize(context, octree, segment, evidence,
                   SegmentTopHeight(octree, segment, context));
}

double FeatureConfidence(Feature feature, const OcclusionSummary& s) {
  const double left = s.side(ImageSide::kLeft), right = s.side(ImageSide::kRight);
  const double top = s.side(ImageSide::kTop), bottom = s.side(ImageSide::kBottom);
  const double top_layer = s.layer(Layer::kTop), middle_layer = s.layer(Layer::kMiddle);
  double hit = 0.0;
  switch (feature) {
    case Feature::kHeight: hit = std::max(top, bottom); break;
    case Feature::kTopArea: hit = std::max(top_layer, top); break;
    case Feature::kTopWidth:
    case Feature::kTopLength:
    case Feature::kBodyTopWidth:
    case Feature::kTopConcaveIndex: hit = top_layer; break;
    case Feature::kBodyMiddleWidth: hit = middle_layer; break;
    case Feature::kVolume: hit = std::max({left, right, top, bottom}); break;
    case Feature::kCircleSurface: hit = std::max(left, right); break;
    case Feature::kColour:
    case Feature::kSift: hit = s.occluded_fraction; break;
  }
  return std::clamp(1.0 - hit, 0.0, 1.0);
}

}  // namespace cogrec::recognition
