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

}  // namespace

Box3d BoxOf(const ObservedObject& object) {
  Box3d box;
  box.center_W = object.center_W;
  box.size_m = {object.width_m, object.depth_m, object.height_m};
  box.yaw_rad = object.yaw_rad;
  return box;
}

void ObjectRegistry::Register(const std::vector<ObservedObject>& objects) {
  for (const ObservedObject& object : objects) {
    if (!(object.width_m > 0.0 && object.depth_m > 0.0 && object.height_m > 0.0)) {
      throw InputError("observation: object " + std::to_string(object.id) +
                       ": width, depth and height must be positive metres");
    }
    const Box3d box = BoxOf(object);
    std::erase_if(entries_, [&](const Entry& e) {
      return e.object.context_id == object.context_id &&
             (e.box.FootprintContains(box.center_W.head<2>()) ||
              box.FootprintContains(e.box.center_W.head<2>()));
    });
    entries_.push_back({object, box});
  }
}

std::vector<Box3d> ObjectRegistry::Boxes() const {
  std::vector<Box3d> boxes;
  for (const Entry& e : entries_) boxes.push_back(e.box);
  return boxes;
}

LookSummary ApplyLook(const SceneObservation& observation, const std::vector<double>& d,
                      const ObjectRegistry& registry, const OcclusionMap& occlusion,
                      const CameraModel& camera, SearchSpace* space) {
  COGREC_CHECK(static_cast<int>(d.size()) == space->cell_count(), "ApplyLook: d has wrong size");
  LookSummary summary;
  // Candidates: objects of this look that may be the target.
  std::vector<Box3d> candidates;
  std::vector<double> candidate_posterior;
  for (std::size_t i = 0; i < observation.objects.size(); ++i) {
    const ObservedObject& o = observation.objects[i];
    if (o.target_posterior <= 0.0) continue;
    candidates.push_back(BoxOf(o));
    candidate_posterior.push_back(std::min(1.0, o.target_posterior));
    if (o.target_posterior > summary.best_candidate_posterior) {
      summary.best_candidate_posterior = o.target_posterior;
      summary.best_candidate = static_cast<int>(i);
    }
  }
  std::vector<Box3d> objects;
  for (const auto& e : registry.entries()) {
    if (e.object.target_posterior <= 0.0) objects.push_back(e.box);
  }
  std::vector<Eigen::Vector3d> object_lo, object_hi;
  for (const Box3d& box : objects) {
    const double c = std::abs(std::cos(box.yaw_rad)), s = std::abs(std::sin(box.yaw_rad));
    const Eigen::Vector3d half(0.5 * (c * box.size_m.x() + s * box.size_m.y()),
                               0.5 * (s * box.size_m.x() + c * box.size_m.y()),
                               0.5 * box.size_m.z());
    object_lo.push_back(box.center_W - half);
    object_hi.push_back(box.center_W + half);
  }
  std::vector<SeenSurface> surfaces;
  for (const ContextObservation& context : observation.contexts) surfaces.emplace_back(context);

  const Eigen::Vector3d camera_W = observation.X_WC.translation();
  const std::vector<double>& p_old = space->p();
  std::vector<double> p(p_old.size(), 0.0);
  std::vector<int> candidate_of(p_old.size(), -1);
  double before = 0.0, after = 0.0;
  for (int c = 0; c < space->cell_count(); ++c) {
    const Eigen::Vector3d q = space->CellCenter(c);
    bool in_object = false;
    for (std::size_t b = 0; b < objects.size(); ++b) {
      // Axis-aligned bounds first: Contains() rotates into the box frame.
      if ((q.array() < object_lo[b].array()).any() || (q.array() > object_hi[b].array()).any()) {
        continue;
      }
      if (objects[b].Contains(q)) {
        in_object = true;
        break;
      }
    }
    if (in_object) {
      ++summary.inside_objects;
      continue;
    }
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      if (candidates[k].Contains(q)) candidate_of[c] = static_cast<int>(k);
    }
    if (candidate_of[c] >= 0) {
      ++summary.candidate_cells;
      continue;
    }
    before += p_old[c];
    bool seen = d[c] > 0.0;
    if (seen && !surfaces.empty()) {
      // The line of sight through the cell, continued to the context's plane.
      const SeenSurface* surface = nullptr;
      for (const SeenSurface& s : surfaces) {
        if (std::abs(s.height_m() - space->columns()[c / space->cells_per_column()].base_z_m) <
            0.05) {
          surface = &s;
        }
      }
      if (surface != nullptr && surface->has_points() && camera_W.z() > q.z()) {
        const double t = (camera_W.z() - surface->height_m()) / (camera_W.z() - q.z());
        const Eigen::Vector2d hit = camera_W.head<2>() + t * (q - camera_W).head<2>();
        seen = !surface->InsideHull(hit) || surface->Seen(hit);
        // Otherwise seen only when the line of sight ends on a registered box behind the cell.
        const Eigen::Vector3d hit_W(hit.x(), hit.y(), surface->height_m());
        for (std::size_t b = 0; b < objects.size() && !seen; ++b) {
          seen = objects[b].FootprintContains(hit) || SegmentHitsBox(q, hit_W, objects[b]);
        }
        for (std::size_t b = 0; b < candidates.size() && !seen; ++b) {
          seen = candidates[b].FootprintContains(hit) || SegmentHitsBox(q, hit_W, candidates[b]);
        }
      }
    }
    if (seen) {
      ++summary.seen_empty;
      p[c] = p_old[c] * (1.0 - d[c]);
    } else {
      ++summary.occluded;
      if (InViewAndRange(camera, observation.X_WC, q)) summary.occluded_in_view.push_back(c);
      p[c] = p_old[c];
    }
    after += p[c];
  }
  summary.missed_mass = before > 0.0 ? after / before : 0.0;
  // Mass of the candidates' cells: each candidate's posterior, shared among its cells.
  std::vector<int> candidate_cells(candidates.size(), 0);
  for (int k : candidate_of) {
    if (k >= 0) ++candidate_cells[k];
  }
  double candidate_mass = 0.0;
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    if (candidate_cells[k] > 0) candidate_mass += candidate_posterior[k];
  }
  if (after <= 0.0 && candidate_mass <= 0.0) {
    summary.missed_mass = 0.0;
    return summary;
  }
  candidate_mass = after > 0.0 ? std::min(candidate_mass, 1.0) : 1.0;
  double total_candidates = 0.0;
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    if (candidate_cells[k] > 0) total_candidates += candidate_posterior[k];
  }
  for (int c = 0; c < space->cell_count(); ++c) {
    if (candidate_of[c] >= 0) {
      const int k = candidate_of[c];
      p[c] = candidate_mass * candidate_posterior[k] / total_candidates / candidate_cells[k];
    } else if (after > 0.0) {
      p[c] *= (1.0 - candidate_mass) / after;
    }
  }
  // Guard the sum against rounding before handing it back.
  double sum = 0.0;
  for (double v : p) sum += v;
  for (double& v : p) v /= sum;
  space->SetP(std::move(p));
  return summary;
}

}  // namespace cogrec::search
