#include "search/belief_update.h"

#include <algorithm>
#include <cmath>

#include "core/input_error.h"

namespace cogrec::search {
namespace {

// Seen bare surface of one context, rasterised at 1 cm and grown by one cell (the points are
// thinned to about one per square centimetre).
class SeenSurface {
 public:
  SeenSurface(const ContextObservation& context) : context_(&context) {
    if (context.seen_surface_xy_W.empty()) return;
    lo_ = hi_ = context.seen_surface_xy_W.front();
    for (const auto& p : context.seen_surface_xy_W) lo_ = lo_.cwiseMin(p), hi_ = hi_.cwiseMax(p);
    lo_ -= Eigen::Vector2d::Constant(2 * kStep);
    nx_ = static_cast<int>((hi_.x() - lo_.x()) / kStep) + 3;
    ny_ = static_cast<int>((hi_.y() - lo_.y()) / kStep) + 3;
    seen_.assign(static_cast<std::size_t>(nx_ * ny_), 0);
    for (const auto& p : context.seen_surface_xy_W) {
      const int ix = static_cast<int>((p.x() - lo_.x()) / kStep);
      const int iy = static_cast<int>((p.y() - lo_.y()) / kStep);
      for (int y = iy - 1; y <= iy + 1; ++y) {
        for (int x = ix - 1; x <= ix + 1; ++x) seen_[y * nx_ + x] = 1;
      }
    }
  }
  bool has_points() const { return !seen_.empty(); }
  double height_m() const { return context_->height_m; }
  bool Seen(const Eigen::Vector2d& p) const {
    const int ix = static_cast<int>(std::floor((p.x() - lo_.x()) / kStep));
    const int iy = static_cast<int>(std::floor((p.y() - lo_.y()) / kStep));
    return ix >= 0 && iy >= 0 && ix < nx_ && iy < ny_ && seen_[iy * nx_ + ix];
  }
  bool InsideHull(const Eigen::Vector2d& p) const {
    const auto& hull = context_->hull_xy_W;
    if (hull.size() < 3) return true;
    for (std::size_t i = 0; i < hull.size(); ++i) {
      const Eigen::Vector2d a = hull[i], b = hull[(i + 1) % hull.size()];
      if ((b - a).x() * (p - a).y() - (b - a).y() * (p - a).x() < 0.0) return false;
    }
    return true;
  }

 private:
  static constexpr double kStep = 0.01;
  const ContextObservation* context_;
  Eigen::Vector2d lo_ = Eigen::Vector2d::Zero(), hi_ = Eigen::Vector2d::Zero();
  int nx_ = 0, ny_ = 0;
  std::vector<char> seen_;
};

// An upright box with its axis-aligned bounds, which reject most cells before Contains()
// rotates them into the box frame.
class BoundedBox {
 public:
  explicit BoundedBox(const Box3d& box) : box_(box) {
    const double c = std::abs(std::cos(box.yaw_rad)), s = std::abs(std::sin(box.yaw_rad));
    const Eigen::Vector3d half(0.5 * (c * box.size_m.x() + s * box.size_m.y()),
                               0.5 * (s * box.size_m.x() + c * box.size_m.y()),
                               0.5 * box.size_m.z());
    lo_ = box.center_W - half;
    hi_ = box.center_W + half;
  }
  const Box3d& box() const { return box_; }
  // Whether the column at xy (W) passes through the box's axis-aligned bounds.
  bool SpansColumn(const Eigen::Vector2d& xy) const {
    return xy.x() >= lo_.x() && xy.y() >= lo_.y() && xy.x() <= hi_.x() && xy.y() <= hi_.y();
  }
  bool Contains(const Eigen::Vector3d& q) const {
    if ((q.array() < lo_.array()).any() || (q.array() > hi_.array()).any()) return false;
    return box_.Contains(q);
  }

 private:
  Box3d box_;
  Eigen::Vector3d lo_, hi_;
};

// This look's candidates, the objects that may be the target; the best goes into the summary.
struct LookCandidates {
  std::vector<BoundedBox> boxes;
  std::vector<double> posterior;
};

LookCandidates CandidatesOf(const SceneObservation& observation, LookSummary* summary) {
  LookCandidates candidates;
  for (std::size_t i = 0; i < observation.objects.size(); ++i) {
    const ObservedObject& o = observation.objects[i];
    if (!o.candidate) continue;
    candidates.boxes.emplace_back(BoxOf(o));
    candidates.posterior.push_back(std::clamp(o.target_posterior, 0.0, 1.0));
    if (o.target_posterior > summary->best_candidate_posterior) {
      summary->best_candidate_posterior = o.target_posterior;
      summary->best_candidate = static_cast<int>(i);
    }
  }
  return candidates;
}

// Whether a cell in view (d > 0) and not hidden by a registered box is seen: its line of sight,
// continued to the context's plane, ends on bare surface seen in this look, beyond the context,
// or on a registered box (`boxes`, then this look's candidates) behind the cell.
bool LineOfSightSeen(const Eigen::Vector3d& q, double base_z_m, const Eigen::Vector3d& camera_W,
                     const std::vector<SeenSurface>& surfaces, const std::vector<BoundedBox>& boxes,
                     const LookCandidates& candidates) {
  const SeenSurface* surface = nullptr;
  for (const SeenSurface& s : surfaces) {
    if (std::abs(s.height_m() - base_z_m) < 0.05) surface = &s;
  }
  if (surface == nullptr || !surface->has_points() || camera_W.z() <= q.z()) return true;
  const double t = (camera_W.z() - surface->height_m()) / (camera_W.z() - q.z());
  const Eigen::Vector2d hit = camera_W.head<2>() + t * (q - camera_W).head<2>();
  if (!surface->InsideHull(hit) || surface->Seen(hit)) return true;
  const Eigen::Vector3d hit_W(hit.x(), hit.y(), surface->height_m());
  auto ends_on = [&](const Box3d& box) {
    return box.FootprintContains(hit) || SegmentHitsBox(q, hit_W, box);
  };
  for (const BoundedBox& b : boxes) {
    if (ends_on(b.box())) return true;
  }
  for (const BoundedBox& b : candidates.boxes) {
    if (ends_on(b.box())) return true;
  }
  return false;
}

// Renormalises p in place: each candidate's cells share its posterior, the other cells (their
// sum `rest`) the remainder. False when no cell can hold the target.
bool FoldInCandidates(const LookCandidates& candidates, const std::vector<int>& candidate_of,
                      double rest, std::vector<double>* p) {
  std::vector<int> cells(candidates.boxes.size(), 0);
  for (int k : candidate_of) {
    if (k >= 0) ++cells[k];
  }
  double total = 0.0;
  for (std::size_t k = 0; k < cells.size(); ++k) {
    if (cells[k] > 0) total += candidates.posterior[k];
  }
  if (rest <= 0.0 && total <= 0.0) return false;
  const double mass = rest > 0.0 ? std::min(total, 1.0) : 1.0;
  for (std::size_t c = 0; c < p->size(); ++c) {
    const int k = candidate_of[c];
    if (k >= 0) {
      (*p)[c] = mass * candidates.posterior[k] / total / cells[k];
    } else if (rest > 0.0) {
      (*p)[c] *= (1.0 - mass) / rest;
    }
  }
  // Guard the sum against rounding.
  double sum = 0.0;
  for (double v : *p) sum += v;
  for (double& v : *p) v /= sum;
  return true;
}

}  // namespace

Box3d BoxOf(const ObservedObject& object) {
  Box3d box;
  box.center_W = object.center_W;
  box.size_m = {object.width_m, object.depth_m, object.height_m};
  box.yaw_rad = object.yaw_rad;
  return box;
}

void ObjectRegistry::Register(const std::vector<ObservedObject>& objects) {
  std::vector<Entry> added;
  for (const ObservedObject& object : objects) {
    if (!(object.width_m > 0.0 && object.depth_m > 0.0 && object.height_m > 0.0)) {
      throw InputError("observation: object " + std::to_string(object.id) +
                       ": width, depth and height must be positive metres");
    }
    added.push_back({object, BoxOf(object)});
  }
  // Only earlier looks' boxes are replaced: one look's segments are distinct objects, even where
  // a loose box (a segment glued to its neighbour) holds another's centre.
  for (const Entry& a : added) {
    std::erase_if(entries_, [&](const Entry& e) {
      return e.object.context_id == a.object.context_id &&
             (e.box.FootprintContains(a.box.center_W.head<2>()) ||
              a.box.FootprintContains(e.box.center_W.head<2>()));
    });
  }
  entries_.insert(entries_.end(), added.begin(), added.end());
}

std::vector<Box3d> ObjectRegistry::Boxes() const {
  std::vector<Box3d> boxes;
  for (const Entry& e : entries_) boxes.push_back(e.box);
  return boxes;
}

bool BeliefParams::IsValid(std::string* error) const {
  if (!(not_target_floor > 0.0 && not_target_floor < 1.0)) {
    *error = "belief.not_target_floor: must be in (0, 1)";
    return false;
  }
  return true;
}

std::vector<double> RegistryFactors(const ObjectRegistry& registry, const SearchSpace& space,
                                    const BeliefParams& params) {
  std::vector<BoundedBox> candidates, others;
  std::vector<double> share;
  for (const ObjectRegistry::Entry& e : registry.entries()) {
    if (e.object.candidate) {
      candidates.emplace_back(e.box);
    } else {
      others.emplace_back(e.box);
      share.push_back(std::max(params.not_target_floor, std::min(1.0, e.object.target_posterior)));
    }
  }
  std::vector<double> factor(space.cell_count(), 1.0);
  // Column by column, against the boxes whose bounds the column passes through: most columns
  // meet none.
  std::vector<std::size_t> spanning;
  for (int column = 0; column < space.column_count() && !others.empty(); ++column) {
    const Eigen::Vector2d& xy = space.columns()[column].xy_W;
    spanning.clear();
    for (std::size_t b = 0; b < others.size(); ++b) {
      if (others[b].SpansColumn(xy)) spanning.push_back(b);
    }
    if (spanning.empty()) continue;
    for (int k = 0; k < space.cells_per_column(); ++k) {
      const int c = column * space.cells_per_column() + k;
      const Eigen::Vector3d q = space.CellCenter(c);
      for (std::size_t b : spanning) {
        if (others[b].Contains(q)) factor[c] = std::min(factor[c], share[b]);
      }
      if (factor[c] < 1.0 &&
          std::any_of(candidates.begin(), candidates.end(),
                      [&](const BoundedBox& box) { return box.Contains(q); })) {
        factor[c] = 1.0;
      }
    }
  }
  return factor;
}

LookSummary ApplyLook(const SceneObservation& observation, const std::vector<double>& d,
                      const ObjectRegistry& registry, const OcclusionMap& occlusion,
                      const CameraModel& camera, SearchSpace* space, const BeliefParams& params) {
  COGREC_CHECK(static_cast<int>(d.size()) == space->cell_count(), "ApplyLook: d has wrong size");
  LookSummary summary;
  const LookCandidates candidates = CandidatesOf(observation, &summary);
  std::vector<BoundedBox> objects;
  for (const auto& e : registry.entries()) {
    if (!e.object.candidate) objects.emplace_back(e.box);
  }
  std::vector<double> factor = RegistryFactors(registry, *space, params);
  std::vector<SeenSurface> surfaces;
  for (const ContextObservation& context : observation.contexts) surfaces.emplace_back(context);

  const Eigen::Vector3d camera_W = observation.X_WC.translation();
  const std::vector<double>& look_p = space->look_p();
  std::vector<double> p(look_p.size(), 0.0);
  std::vector<int> candidate_of(look_p.size(), -1);
  double before = 0.0, after = 0.0;
  for (int c = 0; c < space->cell_count(); ++c) {
    const Eigen::Vector3d q = space->CellCenter(c);
    for (std::size_t k = 0; k < candidates.boxes.size(); ++k) {
      if (candidates.boxes[k].Contains(q)) candidate_of[c] = static_cast<int>(k);
    }
    if (candidate_of[c] >= 0) {
      ++summary.candidate_cells;
      factor[c] = 1.0;
      continue;
    }
    const double prior = look_p[c] * factor[c];
    before += prior;
    if (factor[c] < 1.0) {
      ++summary.inside_objects;
      p[c] = prior;
    } else if (d[c] > 0.0 &&
               LineOfSightSeen(q, space->columns()[c / space->cells_per_column()].base_z_m,
                               camera_W, surfaces, objects, candidates)) {
      ++summary.seen_empty;
      p[c] = prior * (1.0 - d[c]);
    } else {
      ++summary.occluded;
      if (InViewAndRange(camera, observation.X_WC, q)) summary.occluded_in_view.push_back(c);
      p[c] = prior;
    }
    after += p[c];
  }
  summary.missed_mass = before > 0.0 ? after / before : 0.0;
  if (!FoldInCandidates(candidates, candidate_of, after, &p)) {
    summary.missed_mass = 0.0;
    return summary;
  }
  space->SetP(std::move(p), factor);
  return summary;
}

}  // namespace cogrec::search
