#include "recognition/segmentation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>
#include <optional>
#include <set>

#include <pcl/point_types.h>
#include <pcl/segmentation/lccp_segmentation.h>
#include <pcl/segmentation/supervoxel_clustering.h>

#include "core/input_error.h"

namespace cogrec::recognition {
namespace {

class DisjointSets {
 public:
  explicit DisjointSets(int n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), 0); }
  int Find(int a) {
    while (parent_[a] != a) a = parent_[a] = parent_[parent_[a]];
    return a;
  }
  void Join(int a, int b) {
    a = Find(a), b = Find(b);
    if (a != b) parent_[std::max(a, b)] = std::min(a, b);
  }

 private:
  std::vector<int> parent_;
};

// Whether the displacement between neighbouring cells a and b marks no boundary.
bool Joinable(const Cell& a, const Cell& b, const SegmentationParams& params,
              double cos_concave, double cos_convex, double sin_step) {
  const Eigen::Vector3f step = a.mean_C - b.mean_C;
  const float length = step.norm();
  if (length <= 0.0f) return true;
  const Eigen::Vector3f ray = (a.mean_C + b.mean_C).normalized();
  // Step along the line of sight: |step x ray| / |step| is the sine of its angle to the ray.
  if (step.cross(ray).norm() < sin_step * length) return false;
  if (params.max_colour_distance > 0.0 &&
      (a.mean_rgb - b.mean_rgb).norm() > params.max_colour_distance) {
    return false;
  }
  // A cell without a normal (at a depth edge) would bridge anything: it joins by the small-piece
  // merge instead.
  if (a.normal_C.isZero() || b.normal_C.isZero()) return false;
  const double cos_angle = a.normal_C.dot(b.normal_C);
  const Eigen::Vector3f turn = a.normal_C - b.normal_C;
  const bool convex = turn.dot(step) > params.min_convex_alignment * turn.norm() * length;
  return cos_angle >= (convex ? cos_convex : cos_concave);
}

// What the straight gap between the nearest cells of two segments shows: its samples every
// cell size, each classed by the measured point at its pixel. A sample on one of the two
// segments' own points, outside the image or without a reading says nothing and is not counted.
struct GapSamples {
  int hidden = 0;   // a third surface, clearly nearer than the gap, hides it
  int visible = 0;  // the measured surface lies at or behind the gap: the gap is seen empty
};

GapSamples ClassifyGap(const Eigen::Vector3f& a, const Eigen::Vector3f& b, float step_m,
                       const OrganizedCloud& cloud, const CameraIntrinsics& K,
                       const std::vector<int>& part_of_pixel, int part_a, int part_b,
                       double margin_m) {
  GapSamples out;
  const Eigen::Vector3f gap = b - a;
  const int steps = static_cast<int>(gap.norm() / step_m);
  for (int k = 1; k < steps; ++k) {
    const Eigen::Vector3f q = a + gap * (static_cast<float>(k) / steps);
    const Eigen::Vector2d uv = K.Project(q.cast<double>());
    const int u = static_cast<int>(std::lround(uv.x())), v = static_cast<int>(std::lround(uv.y()));
    if (u < 0 || v < 0 || u >= cloud.width || v >= cloud.height) continue;
    const int i = v * cloud.width + u;
    if (part_of_pixel[i] == part_a || part_of_pixel[i] == part_b || !cloud.IsValid(i)) continue;
    if (cloud.p_C[i].z() < q.z() - margin_m * std::max(1.0f, q.z() * q.z())) {
      ++out.hidden;
    } else {
      ++out.visible;
    }
  }
  return out;
}

// Mean sine of the angles at which the cells two apart (about 1 cm) rise off cell c's tangent
// plane toward the camera: clearly positive only in a concave crease. Kinect depth rounds a
// crease over more than a cell, so that no single neighbour pair folds sharply there.
float MeanRise(const Octree& octree, int c, int apart) {
  const Cell& cell = octree.cell(c);
  if (cell.normal_C.isZero()) return 0.0f;
  const std::array<int, 3>& k = cell.key;
  float sum = 0.0f;
  int count = 0;
  for (int dz = -apart; dz <= apart; dz += apart) {
    for (int dy = -apart; dy <= apart; dy += apart) {
      for (int dx = -apart; dx <= apart; dx += apart) {
        const int m = octree.CellAt(k[0] + dx, k[1] + dy, k[2] + dz);
        if (m < 0 || m == c) continue;
        const Eigen::Vector3f d = octree.cell(m).mean_C - cell.mean_C;
        const float length = d.norm();
        if (length <= 0.0f) continue;
        sum += d.dot(cell.normal_C) / length;
        ++count;
      }
    }
  }
  return count > 0 ? sum / count : 0.0f;
}

// Nearest cells are sought among at most kProbe cells a segment; the normals near the gap are
// averaged over kNearGapM around its ends [m].
constexpr std::size_t kProbe = 200;
constexpr float kNearGapM = 0.02f;

// One segment as the occluded-gap join sees it.
struct PartSummary {
  int root = -1;
  std::vector<int> cells;
  std::vector<int> probes;  // at most kProbe of its cells, evenly spread
  int top_z = 0;  // the highest cell's height index
};

// Mean normal of the part's cells within radius_m of p (zero when none has one).
Eigen::Vector3f NearEndNormal(const Octree& octree, const PartSummary& part,
                              const Eigen::Vector3f& p, float radius_m) {
  Eigen::Vector3f normal = Eigen::Vector3f::Zero();
  for (int c : part.cells) {
    const Cell& cell = octree.cell(c);
    if ((cell.mean_C - p).squaredNorm() <= radius_m * radius_m) normal += cell.normal_C;
  }
  return normal.norm() > 0.0f ? normal.normalized() : normal;
}

// The segments of at least min_segment_points, each with its probes and top, and which of them
// each pixel belongs to (-1: none).
std::vector<PartSummary> SummariseParts(const Octree& octree, const SegmentationParams& params,
                                        const std::vector<int>& points, int pixel_count,
                                        DisjointSets* sets, std::vector<int>* part_of_pixel) {
  std::vector<PartSummary> parts;
  std::vector<int> part_of_root(octree.cell_count(), -1);
  for (int c = 0; c < octree.cell_count(); ++c) {
    const int r = sets->Find(c);
    if (points[r] < params.min_segment_points) continue;
    if (part_of_root[r] < 0) {
      part_of_root[r] = static_cast<int>(parts.size());
      parts.emplace_back();
      parts.back().root = r;
    }
    parts[part_of_root[r]].cells.push_back(c);
  }
  part_of_pixel->assign(pixel_count, -1);
  for (std::size_t s = 0; s < parts.size(); ++s) {
    PartSummary& part = parts[s];
    const std::size_t stride = (part.cells.size() + kProbe - 1) / kProbe;
    part.top_z = octree.cell(part.cells.front()).key[2];
    for (std::size_t k = 0; k < part.cells.size(); ++k) {
      if (k % stride == 0) part.probes.push_back(part.cells[k]);
      part.top_z = std::max(part.top_z, octree.cell(part.cells[k]).key[2]);
      for (int i : octree.CellPixels(part.cells[k])) (*part_of_pixel)[i] = static_cast<int>(s);
    }
  }
  return parts;
}

// Parts of one object that a nearer one splits: a pair joins when the straight gap between their
// nearest cells is hidden by a third surface, not seen empty, and the parts continue one surface
// across it (tops level, normals near the gap alike).
void JoinOccludedParts(const Octree& octree, const OrganizedCloud& cloud,
                       const CameraIntrinsics& intrinsics, const SegmentationParams& params,
                       const std::vector<int>& points, DisjointSets* sets) {
  std::vector<int> part_of_pixel;
  const std::vector<PartSummary> parts =
      SummariseParts(octree, params, points, cloud.size(), sets, &part_of_pixel);
  const float cell = static_cast<float>(octree.params().cell_size_m);
  const float max_gap2 = static_cast<float>(params.max_occluded_gap_m * params.max_occluded_gap_m);
  std::vector<std::pair<int, int>> joins;
  for (std::size_t a = 0; a < parts.size(); ++a) {
    for (std::size_t b = a + 1; b < parts.size(); ++b) {
      float best = max_gap2;
      int ca = -1, cb = -1;
      for (int p : parts[a].probes) {
        for (int q : parts[b].probes) {
          const float d2 = (octree.cell(p).mean_C - octree.cell(q).mean_C).squaredNorm();
          if (d2 < best) best = d2, ca = p, cb = q;
        }
      }
      if (ca < 0) continue;
      const Eigen::Vector3f pa = octree.cell(ca).mean_C, pb = octree.cell(cb).mean_C;
      const GapSamples gap = ClassifyGap(pa, pb, cell, cloud, intrinsics, part_of_pixel,
                                         static_cast<int>(a), static_cast<int>(b),
                                         params.occlusion_margin_m);
      const Eigen::Vector3f normal_a = NearEndNormal(octree, parts[a], pa, kNearGapM);
      const Eigen::Vector3f normal_b = NearEndNormal(octree, parts[b], pb, kNearGapM);
      const double top_difference_m = cell * std::abs(parts[a].top_z - parts[b].top_z);
      const bool one_object =
          gap.hidden >= params.min_hidden_gap_samples &&
          gap.visible <= params.max_visible_gap_fraction * (gap.hidden + gap.visible) &&
          top_difference_m <= params.max_occluded_top_difference_m + 1e-6 &&
          normal_a.dot(normal_b) >= params.min_occluded_normal_cos;
      if (one_object) joins.emplace_back(parts[a].root, parts[b].root);
    }
  }
  for (const auto& [a, b] : joins) sets->Join(a, b);
}

// Chromaticity r/(r+g+b) etc. is scaled by this, so that colour distances read on the scale of
// RGB distances.
constexpr double kChromaScale = 255.0;

// A cell's points times their mean chromaticity (shading changes brightness, not it).
Eigen::Vector3d WeightedChroma(const Cell& cell) {
  const Eigen::Vector3d rgb = cell.mean_rgb.cast<double>();
  return cell.point_count * kChromaScale * rgb / std::max(rgb.sum(), 1.0);
}

// Points per root of sets (zero for cells that are not roots).
std::vector<int> PointsPerRoot(const Octree& octree, DisjointSets* sets) {
  std::vector<int> points(octree.cell_count(), 0);
  for (int c = 0; c < octree.cell_count(); ++c) points[sets->Find(c)] += octree.cell(c).point_count;
  return points;
}

// Segments with fewer than merge_below_points points join the segment they share the most
// boundary pairs with, smallest first, until none is left that touches another. *points: points
// per root, kept current.
void MergeSmallPieces(const Octree& octree, const SegmentationParams& params,
                      const std::vector<std::pair<int, int>>& boundaries, DisjointSets* sets,
                      std::vector<int>* points_per_root) {
  if (params.merge_below_points <= 0) return;
  const int n = octree.cell_count();
  std::vector<int>& points = *points_per_root;
  for (bool merged = true; merged;) {
    merged = false;
    // Contacts (root, other root, count), sorted: a sort is much cheaper than a map when crease
    // bands leave many single cells.
    std::vector<std::pair<int, int>> touching;
    for (const auto& [a, b] : boundaries) {
      const int ra = sets->Find(a), rb = sets->Find(b);
      if (ra == rb) continue;
      touching.emplace_back(ra, rb);
      touching.emplace_back(rb, ra);
    }
    std::sort(touching.begin(), touching.end());
    std::vector<std::pair<std::pair<int, int>, int>> contact;
    for (const auto& pair : touching) {
      if (contact.empty() || contact.back().first != pair) contact.push_back({pair, 0});
      ++contact.back().second;
    }
    std::vector<int> small;
    for (int c = 0; c < n; ++c) {
      if (sets->Find(c) == c && points[c] < params.merge_below_points) small.push_back(c);
    }
    std::sort(small.begin(), small.end(), [&](int a, int b) { return points[a] < points[b]; });
    // Point-weighted chromaticity per root, for the colour gate.
    std::vector<Eigen::Vector3d> chroma;
    if (params.min_kept_piece_colour_distance > 0.0) {
      chroma.assign(n, Eigen::Vector3d::Zero());
      for (int c = 0; c < n; ++c) chroma[sets->Find(c)] += WeightedChroma(octree.cell(c));
    }
    // A piece big enough to stand alone keeps apart from a neighbour of another colour: the
    // sliver of an object that a nearer one hides, not a fragment of that neighbour.
    auto keeps_apart = [&](int piece, int other) {
      if (chroma.empty() || points[piece] < params.min_segment_points) return false;
      const Eigen::Vector3d a = chroma[piece] / std::max(points[piece], 1);
      const Eigen::Vector3d b = chroma[other] / std::max(points[other], 1);
      return (a - b).norm() > params.min_kept_piece_colour_distance;
    };
    for (int s : small) {
      if (sets->Find(s) != s) continue;
      int best = -1, best_contact = 0;
      auto it = std::lower_bound(contact.begin(), contact.end(), std::pair(s, -1),
                                 [](const auto& entry, const std::pair<int, int>& key) {
                                   return entry.first < key;
                                 });
      for (; it != contact.end() && it->first.first == s; ++it) {
        const int other = sets->Find(it->first.second);
        if (other != s && it->second > best_contact) best = other, best_contact = it->second;
      }
      if (best < 0 || keeps_apart(s, best)) continue;
      sets->Join(s, best);
      // The joined root's points and colour, for the gate's later pieces.
      const int root = sets->Find(s);
      points[root] = points[s] + points[best];
      if (!chroma.empty()) chroma[root] = (chroma[s] + chroma[best]).eval();
      merged = true;
    }
    if (merged) points = PointsPerRoot(octree, sets);
  }
}

// The neighbour pairs (a < b) of cells in different segments.
std::vector<std::pair<int, int>> SegmentBorders(const Octree& octree, DisjointSets* sets) {
  std::vector<std::pair<int, int>> borders;
  for (int c = 0; c < octree.cell_count(); ++c) {
    octree.ForEachNeighbour(c, [&](int m) {
      if (m > c && sets->Find(c) != sets->Find(m)) borders.emplace_back(c, m);
    });
  }
  return borders;
}

// Splits each segment of *sets where its patches (cubes of convexity_patch_m, cut by segment)
// meet concavely, by PCL's LCCP on the patches' centroids and mean normals: pieces that only
// concave connections join become segments of their own. Patches without a normal stay alone.
void SplitAtConcavePatches(const Octree& octree, const SegmentationParams& params,
                           DisjointSets* sets) {
  using Patch = pcl::Supervoxel<pcl::PointXYZRGBA>;
  const int n = octree.cell_count();
  const int size = std::max(
      1, static_cast<int>(std::lround(params.convexity_patch_m / octree.params().cell_size_m)));
  auto coarse = [size](int k) { return k >= 0 ? k / size : -((-k + size - 1) / size); };
  // Patch of each cell, numbered from 1 as LCCP's labels are.
  std::map<std::array<int, 4>, std::uint32_t> patch_of_key;
  std::vector<std::uint32_t> patch_of_cell(n);
  std::vector<Eigen::Vector3f> centroid_sum(1), normal_sum(1);
  std::vector<float> weight(1);
  for (int c = 0; c < n; ++c) {
    const Cell& cell = octree.cell(c);
    const std::array<int, 4> key{sets->Find(c), coarse(cell.key[0]), coarse(cell.key[1]),
                                 coarse(cell.key[2])};
    auto [it, added] = patch_of_key.emplace(key, static_cast<std::uint32_t>(weight.size()));
    if (added) {
      centroid_sum.emplace_back(Eigen::Vector3f::Zero());
      normal_sum.emplace_back(Eigen::Vector3f::Zero());
      weight.push_back(0.0f);
    }
    const std::uint32_t p = it->second;
    patch_of_cell[c] = p;
    centroid_sum[p] += cell.point_count * cell.mean_C;
    normal_sum[p] += cell.point_count * cell.normal_C;
    weight[p] += cell.point_count;
  }
  std::map<std::uint32_t, Patch::Ptr> patches;
  std::vector<char> has_normal(weight.size(), 0);
  for (std::uint32_t p = 1; p < weight.size(); ++p) {
    if (normal_sum[p].norm() <= 0.0f) continue;
    has_normal[p] = 1;
    auto patch = std::make_shared<Patch>();
    patch->centroid_.getVector3fMap() = centroid_sum[p] / weight[p];
    patch->normal_.getNormalVector3fMap() = normal_sum[p].normalized();
    patches.emplace(p, std::move(patch));
  }
  std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
  for (int c = 0; c < n; ++c) {
    const std::uint32_t pc = patch_of_cell[c];
    if (!has_normal[pc]) continue;
    octree.ForEachNeighbour(c, [&](int m) {
      const std::uint32_t pm = patch_of_cell[m];
      if (pm > pc && has_normal[pm] && sets->Find(m) == sets->Find(c)) edges.emplace(pc, pm);
    });
  }
  std::multimap<std::uint32_t, std::uint32_t> adjacency(edges.begin(), edges.end());
  pcl::LCCPSegmentation<pcl::PointXYZRGBA> lccp;
  lccp.setConcavityToleranceThreshold(
      static_cast<float>(params.max_patch_concave_angle_rad * 180.0 / 3.14159265358979));
  lccp.setSanityCheck(true);
  lccp.setKFactor(0);
  lccp.setInputSupervoxels(patches, adjacency);
  lccp.segment();
  std::map<std::uint32_t, std::uint32_t> piece_of_patch;
  lccp.getSupervoxelToSegmentMap(piece_of_patch);

  // One segment a piece; a patch without a normal is a piece of its own.
  DisjointSets split(n);
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> first_cell;
  for (int c = 0; c < n; ++c) {
    const auto it = piece_of_patch.find(patch_of_cell[c]);
    const std::pair<std::uint32_t, std::uint32_t> piece =
        it != piece_of_patch.end() ? std::pair(1u, it->second) : std::pair(0u, patch_of_cell[c]);
    const auto [first, added] = first_cell.emplace(piece, c);
    if (!added) split.Join(first->second, c);
  }
  *sets = std::move(split);
}

// Cells whose normals lean up (or down) by more than 45 degrees from the horizontal are not
// sides.
constexpr float kMaxSideNormalUp = 0.7071f;
// Cells whose normals lie within 25 degrees of up are a top (a ledge when sides rise above it).
constexpr float kMinLedgeNormalUp = 0.9063f;

// Side normals' azimuths are histogrammed in this many bins round the up axis.
constexpr int kFacingBins = 12;

// What a segment's sides show in one height layer of the octree.
struct SideLayer {
  double points = 0.0;       // all the layer's points
  double side_points = 0.0;  // those of side cells
  double top_points = 0.0;   // those of cells facing up (kMinLedgeNormalUp)
  Eigen::Vector3d chroma = Eigen::Vector3d::Zero();  // side points' chromaticity, summed
  // The side cells' bounds in the plane's x and y [cells]: min x, max x, min y, max y.
  Eigen::Vector4d bounds{1e9, -1e9, 1e9, -1e9};
  // Side points by the azimuth their normal faces, softly binned.
  std::array<double, kFacingBins> facing{};
};

// The same over a band of layers: means, and the facing histogram normalised.
struct SideBand {
  double side_points = 0.0, top_points = 0.0;
  Eigen::Vector3d colour = Eigen::Vector3d::Zero();
  Eigen::Vector4d outline = Eigen::Vector4d::Zero();
  std::array<double, kFacingBins> facing{};
};

SideBand BandOf(const std::vector<SideLayer>& layers, int from, int to) {
  SideBand band;
  int filled = 0;
  for (int z = from; z < to; ++z) {
    const SideLayer& layer = layers[z];
    band.top_points += layer.top_points;
    if (layer.side_points <= 0.0) continue;
    band.side_points += layer.side_points;
    band.colour += layer.chroma;
    band.outline += layer.bounds;
    for (int k = 0; k < kFacingBins; ++k) band.facing[k] += layer.facing[k];
    ++filled;
  }
  if (band.side_points > 0.0) {
    band.colour /= band.side_points;
    for (double& f : band.facing) f /= band.side_points;
  }
  if (filled > 0) band.outline /= filled;
  return band;
}

std::vector<SideLayer> SideLayers(const Octree& octree, const std::vector<int>& cells, int lo,
                                  int layers) {
  // Two horizontal axes to measure azimuths against.
  const Eigen::Vector3f up = octree.up_C();
  const Eigen::Vector3f x = up.unitOrthogonal();
  const Eigen::Vector3f y = up.cross(x);
  std::vector<SideLayer> side(layers);
  for (int c : cells) {
    const Cell& cell = octree.cell(c);
    SideLayer& layer = side[cell.key[2] - lo];
    layer.points += cell.point_count;
    if (cell.normal_C.isZero()) continue;
    const float normal_up = cell.normal_C.dot(up);
    if (normal_up >= kMinLedgeNormalUp) layer.top_points += cell.point_count;
    // Sides only: a box's top, seen from above, reaches back and takes the light otherwise.
    if (std::abs(normal_up) > kMaxSideNormalUp) continue;
    layer.side_points += cell.point_count;
    layer.chroma += WeightedChroma(cell);
    Eigen::Vector4d& b = layer.bounds;
    b = Eigen::Vector4d(std::min(b[0], double(cell.key[0])), std::max(b[1], double(cell.key[0])),
                        std::min(b[2], double(cell.key[1])), std::max(b[3], double(cell.key[1])));
    const double azimuth = std::atan2(cell.normal_C.dot(y), cell.normal_C.dot(x));
    const double at = (azimuth + M_PI) / (2.0 * M_PI) * kFacingBins;
    const int k = static_cast<int>(at);  // 0 .. kFacingBins: at >= 0
    const double w = at - k;
    layer.facing[k % kFacingBins] += (1.0 - w) * cell.point_count;
    layer.facing[(k + 1) % kFacingBins] += w * cell.point_count;
  }
  return side;
}

// Whether the band above stands within the band below's outline, give or take `margin` cells: an
// object on a support, not the part of one that rises above a nearer object hiding the rest.
bool Supported(const SideBand& below, const SideBand& above, double margin) {
  return above.outline[0] >= below.outline[0] - margin &&
         above.outline[1] <= below.outline[1] + margin &&
         above.outline[2] >= below.outline[2] - margin &&
         above.outline[3] <= below.outline[3] + margin;
}

// Whether the middle of the band above's outline lies within the band below's outline: an object
// centred on a support, wider or narrower, not the part of one that rises beside or behind
// another.
bool Centred(const SideBand& below, const SideBand& above) {
  const double x = 0.5 * (above.outline[0] + above.outline[1]);
  const double y = 0.5 * (above.outline[2] + above.outline[3]);
  return x >= below.outline[0] && x <= below.outline[1] && y >= below.outline[2] &&
         y <= below.outline[3];
}

// How strongly a seam between bands `below` and `above` shows one object standing on another,
// as a multiple of what a cut needs (>= 1: cut), or 0 when their outlines do not step.
double SeamStrength(const SideBand& below, const SideBand& above,
                    const SegmentationParams& params, double min_step_cells) {
  const double step = (above.outline - below.outline).cwiseAbs().maxCoeff();
  if (step < min_step_cells) return 0.0;
  const double colour = (above.colour - below.colour).norm();
  // A top facing up just below the seam, with sides rising above it, is a support: a smaller
  // colour change suffices there.
  const bool on_ledge = params.min_ledge_seam_colour_distance > 0.0 &&
                        below.top_points >= params.min_seam_ledge_points;
  double strength = 0.0;
  if (params.min_seam_colour_distance > 0.0) {
    double needed = params.min_seam_colour_distance;
    // The wider the step under a centred band, the surer the stack: the colour change needed
    // falls with the step, down to min_stepped_seam_colour_distance.
    if (params.min_stepped_seam_colour_distance > 0.0 && Centred(below, above)) {
      needed = std::clamp(needed * min_step_cells / step, params.min_stepped_seam_colour_distance,
                          needed);
    }
    strength = colour / needed;
  }
  if (on_ledge) strength = std::max(strength, colour / params.min_ledge_seam_colour_distance);
  if (params.min_seam_facing_change > 0.0 && Supported(below, above, min_step_cells)) {
    // Total variation between the directions the sides face: a box set turned on another.
    double change = 0.0;
    for (int k = 0; k < kFacingBins; ++k) change += std::abs(above.facing[k] - below.facing[k]);
    strength = std::max(strength, 0.5 * change / params.min_seam_facing_change);
  }
  return strength;
}

// The height layer (key[2]) at which the upper side of the segment of `cells` starts, at its
// strongest seam (SplitAtSeams), or none. `band`: seam_band_m in layers.
std::optional<int> SeamLayer(const Octree& octree, const SegmentationParams& params,
                             const std::vector<int>& cells, int band) {
  int lo = octree.cell(cells[0]).key[2], hi = lo;
  for (int c : cells) {
    lo = std::min(lo, octree.cell(c).key[2]);
    hi = std::max(hi, octree.cell(c).key[2]);
  }
  const int layers = hi - lo + 1;
  if (layers < 2 * band) return std::nullopt;
  const std::vector<SideLayer> side = SideLayers(octree, cells, lo, layers);
  double total = 0.0;
  for (const SideLayer& layer : side) total += layer.points;
  const double min_step_cells = params.min_seam_outline_step_m / octree.params().cell_size_m;
  int best = -1;
  double best_strength = 1.0;
  double points_below = 0.0;
  for (int s = 0; s + band <= layers; ++s) {
    if (s > 0) points_below += side[s - 1].points;
    if (s < band || points_below < params.merge_below_points ||
        total - points_below < params.merge_below_points) {
      continue;
    }
    SideBand below = BandOf(side, s - band, s);
    const SideBand above = BandOf(side, s, s + band);
    // The lower object's top may share the seam's layer with the upper one's first sides.
    below.top_points += side[s].top_points;
    if (below.side_points <= 0.0 || above.side_points <= 0.0) continue;
    const double strength = SeamStrength(below, above, params, min_step_cells);
    if (strength > best_strength) best = s, best_strength = strength;
  }
  if (best < 0) return std::nullopt;
  return lo + best;
}

// Cuts each segment at its strongest horizontal seam (SeamStrength: the sides change colour, or
// the directions they face, where the outline steps).
void SplitAtSeams(const Octree& octree, const SegmentationParams& params,
                  const std::vector<int>& points, DisjointSets* sets) {
  const int n = octree.cell_count();
  const int band = std::max(
      1, static_cast<int>(std::lround(params.seam_band_m / octree.params().cell_size_m)));
  std::map<int, std::vector<int>> cells_of;
  for (int c = 0; c < n; ++c) {
    const int r = sets->Find(c);
    if (points[r] >= 2 * params.merge_below_points) cells_of[r].push_back(c);
  }
  // The height layer at which each segment's upper side starts, or none.
  std::map<int, int> seam_of;
  for (const auto& [root, cells] : cells_of) {
    if (const auto seam = SeamLayer(octree, params, cells, band)) seam_of[root] = *seam;
  }
  if (seam_of.empty()) return;
  // Neighbours join again unless a seam runs between them.
  auto side = [&](int c) {
    const auto it = seam_of.find(sets->Find(c));
    return it == seam_of.end() ? 0 : (octree.cell(c).key[2] >= it->second ? 2 : 1);
  };
  std::vector<int> root(n), side_of(n);
  for (int c = 0; c < n; ++c) root[c] = sets->Find(c), side_of[c] = side(c);
  DisjointSets split(n);
  for (int c = 0; c < n; ++c) {
    octree.ForEachNeighbour(c, [&](int m) {
      if (root[m] == root[c] && side_of[m] == side_of[c]) split.Join(c, m);
    });
  }
  *sets = std::move(split);
}

}  // namespace

bool SegmentationParams::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    if (error != nullptr) *error = message;
    return false;
  };
  if (!(max_concave_angle_rad > 0.0 && max_concave_angle_rad <= 3.15)) {
    return fail("max_concave_angle_rad: must be in (0, pi]");
  }
  if (!(max_convex_angle_rad > 0.0 && max_convex_angle_rad <= 3.15)) {
    return fail("max_convex_angle_rad: must be in (0, pi]");
  }
  if (!(min_convex_alignment >= 0.0 && min_convex_alignment < 1.0)) {
    return fail("min_convex_alignment: must be in [0, 1)");
  }
  if (!(min_step_to_ray_angle_rad >= 0.0 && min_step_to_ray_angle_rad < 1.5)) {
    return fail("min_step_to_ray_angle_rad: must be in [0, 1.5)");
  }
  if (!(min_crease_rise_rad >= 0.0 && min_crease_rise_rad < 1.5)) {
    return fail("min_crease_rise_rad: must be 0 (off) or in (0, 1.5)");
  }
  if (max_crease_baseline_cells < 2) return fail("max_crease_baseline_cells: must be at least 2");
  if (!(convexity_patch_m >= 0.0 && convexity_patch_m <= 0.2)) {
    return fail("convexity_patch_m: must be 0 (off) or in (0, 0.2] m");
  }
  if (!(max_patch_concave_angle_rad >= 0.0 && max_patch_concave_angle_rad <= 3.15)) {
    return fail("max_patch_concave_angle_rad: must be in [0, pi]");
  }
  if (!(max_colour_distance >= 0.0)) return fail("max_colour_distance: must be 0 (off) or more");
  if (!(min_seam_colour_distance >= 0.0)) {
    return fail("min_seam_colour_distance: must be 0 (off) or more");
  }
  if (!(seam_band_m > 0.0)) return fail("seam_band_m: must be positive");
  if (!(min_seam_outline_step_m >= 0.0)) {
    return fail("min_seam_outline_step_m: must be 0 or more");
  }
  if (!(min_ledge_seam_colour_distance >= 0.0)) {
    return fail("min_ledge_seam_colour_distance: must be 0 (off) or more");
  }
  if (!(min_seam_ledge_points >= 0.0)) return fail("min_seam_ledge_points: must be 0 or more");
  if (!(min_stepped_seam_colour_distance >= 0.0)) {
    return fail("min_stepped_seam_colour_distance: must be 0 (off) or more");
  }
  if (!(min_kept_piece_colour_distance >= 0.0)) {
    return fail("min_kept_piece_colour_distance: must be 0 (off) or more");
  }
  if (!(min_seam_facing_change >= 0.0 && min_seam_facing_change <= 1.0)) {
    return fail("min_seam_facing_change: must be 0 (off) or in (0, 1]");
  }
  if (min_segment_points < 1) return fail("min_segment_points: must be at least 1");
  if (merge_below_points < 0) return fail("merge_below_points: must be 0 (off) or more");
  if (!(max_occluded_gap_m >= 0.0)) return fail("max_occluded_gap_m: must be 0 (off) or more");
  if (!(occlusion_margin_m > 0.0)) return fail("occlusion_margin_m: must be positive");
  if (min_hidden_gap_samples < 1) return fail("min_hidden_gap_samples: must be at least 1");
  if (!(max_visible_gap_fraction >= 0.0 && max_visible_gap_fraction < 1.0)) {
    return fail("max_visible_gap_fraction: must be in [0, 1)");
  }
  if (!(max_occluded_top_difference_m >= 0.0)) {
    return fail("max_occluded_top_difference_m: must be 0 or more");
  }
  if (!(min_occluded_normal_cos >= -1.0 && min_occluded_normal_cos <= 1.0)) {
    return fail("min_occluded_normal_cos: must be in [-1, 1]");
  }
  return true;
}

std::vector<ObjectSegment> SegmentOctree(const Octree& octree, const OrganizedCloud& cloud,
                                         const CameraIntrinsics& intrinsics,
                                         const SegmentationParams& params,
                                         const SensorModelParams& sensor) {
  std::string error;
  if (!params.IsValid(&error)) throw InputError("SegmentationParams: " + error);
  if (!sensor.IsValid(&error)) throw InputError("SensorModelParams: " + error);
  const int n = octree.cell_count();
  const double cos_concave = std::cos(params.max_concave_angle_rad);
  const double cos_convex = std::cos(params.max_convex_angle_rad);
  const double sin_step = std::sin(params.min_step_to_ray_angle_rad);

  // Crease cells grown by their neighbours: a band at least three cells wide, which a region
  // growing over 26 neighbours cannot cross diagonally. Only where the rise looked for over the
  // baseline exceeds a depth step, so that quantised depth on a flat face does not read as one.
  std::vector<char> in_crease(n, 0);
  if (params.min_crease_rise_rad > 0.0) {
    const float sin_rise = static_cast<float>(std::sin(params.min_crease_rise_rad));
    for (int c = 0; c < n; ++c) {
      // The rise is read over cells `apart` apart, the fewest whose rise exceeds a depth step.
      const double z = octree.cell(c).mean_C.z();
      const double step_m = sensor.DepthStepM(z);
      const int apart = std::max(2, static_cast<int>(std::ceil(
                                        step_m / (octree.params().cell_size_m * sin_rise))));
      if (apart > params.max_crease_baseline_cells) continue;
      if (MeanRise(octree, c, apart) <= sin_rise) continue;
      in_crease[c] = 1;
      octree.ForEachNeighbour(c, [&](int m) { in_crease[m] = 1; });
    }
  }

  // Region growing as union-find over the neighbour pairs; boundary pairs are kept for merging.
  DisjointSets sets(n);
  std::vector<std::pair<int, int>> boundaries;
  for (int c = 0; c < n; ++c) {
    octree.ForEachNeighbour(c, [&](int m) {
      if (m <= c) return;
      if (!in_crease[c] && !in_crease[m] &&
          Joinable(octree.cell(c), octree.cell(m), params, cos_concave, cos_convex, sin_step)) {
        sets.Join(c, m);
      } else {
        boundaries.emplace_back(c, m);
      }
    });
  }
  std::vector<int> points = PointsPerRoot(octree, &sets);

  // Small pieces (noise, handles, fringes) join the segment they share the longest border with.
  MergeSmallPieces(octree, params, boundaries, &sets, &points);

  // After a split, pieces too small to stand alone join the segment they touch most again.
  auto merge_small_pieces_again = [&] {
    boundaries = SegmentBorders(octree, &sets);
    points = PointsPerRoot(octree, &sets);
    MergeSmallPieces(octree, params, boundaries, &sets, &points);
  };

  // Segments fold concavely between larger patches where two objects touch.
  if (params.convexity_patch_m > 0.0) {
    SplitAtConcavePatches(octree, params, &sets);
    merge_small_pieces_again();
  }

  // One object stacked on another: its sides change colour or the directions they face.
  if (params.min_seam_colour_distance > 0.0 || params.min_ledge_seam_colour_distance > 0.0 ||
      params.min_seam_facing_change > 0.0) {
    SplitAtSeams(octree, params, points, &sets);
    merge_small_pieces_again();
  }

  // Parts of one object that a nearer one splits: the gap between them is hidden.
  if (params.max_occluded_gap_m > 0.0) {
    JoinOccludedParts(octree, cloud, intrinsics, params, points, &sets);
    points = PointsPerRoot(octree, &sets);
  }

  std::vector<int> root_segment(n, -1);
  std::vector<ObjectSegment> segments;
  for (int c = 0; c < n; ++c) {
    const int r = sets.Find(c);
    if (points[r] < params.min_segment_points) continue;
    if (root_segment[r] < 0) {
      root_segment[r] = static_cast<int>(segments.size());
      segments.emplace_back();
    }
    ObjectSegment& segment = segments[root_segment[r]];
    segment.cells.push_back(c);
    for (int i : octree.CellPixels(c)) segment.pixels.push_back(i);
    segment.point_count += octree.cell(c).point_count;
    segment.centroid_C += octree.cell(c).point_count * octree.cell(c).mean_C.cast<double>();
  }
  for (ObjectSegment& segment : segments) segment.centroid_C /= segment.point_count;
  NumberByPointCount(&segments);
  return segments;
}

ObjectSegment JoinSegments(const ObjectSegment& a, const ObjectSegment& b) {
  ObjectSegment whole;
  for (const ObjectSegment* part : {&a, &b}) {
    whole.cells.insert(whole.cells.end(), part->cells.begin(), part->cells.end());
    whole.pixels.insert(whole.pixels.end(), part->pixels.begin(), part->pixels.end());
    whole.centroid_C += part->point_count * part->centroid_C;
    whole.point_count += part->point_count;
  }
  whole.centroid_C /= std::max(whole.point_count, 1);
  std::sort(whole.cells.begin(), whole.cells.end());
  std::sort(whole.pixels.begin(), whole.pixels.end());
  whole.id = std::min(a.id, b.id);
  whole.base_height_m = std::min(a.base_height_m, b.base_height_m);
  whole.carries_object = a.carries_object || b.carries_object;
  return whole;
}

void NumberByPointCount(std::vector<ObjectSegment>* segments) {
  std::stable_sort(segments->begin(), segments->end(),
                   [](const ObjectSegment& a, const ObjectSegment& b) {
                     return a.point_count > b.point_count;
                   });
  for (std::size_t k = 0; k < segments->size(); ++k) (*segments)[k].id = static_cast<int>(k) + 1;
}

}  // namespace cogrec::recognition
