#pragma once

#include <vector>

#include "core/scene_observation.h"
#include "search/camera_model.h"
#include "search/occlusion.h"
#include "search/search_space.h"
#include "search/search_world.h"

namespace cogrec::search {

// The boxes registered from recognition so far (paper section 3.3), one per physical object: a new
// observation of an object replaces the registered box it overlaps.
class ObjectRegistry {
 public:
  struct Entry {
    ObservedObject object;
    Box3d box;
  };
  void Register(const std::vector<ObservedObject>& objects);
  const std::vector<Entry>& entries() const { return entries_; }
  std::vector<Box3d> Boxes() const;

 private:
  std::vector<Entry> entries_;
};

Box3d BoxOf(const ObservedObject& object);

// How the last look classified the cells of Ω.
struct LookSummary {
  int seen_empty = 0;       // in view, not hidden, their line of sight reached observed surface
  int inside_objects = 0;   // inside a registered (non-candidate) box: cannot hold the target
  int occluded = 0;         // neither: keep their (renormalised) probability
  // The occluded cells that are in the camera's field of view and range: the occluded area this
  // look found (paper section 3.3), as indices into the search space.
  std::vector<int> occluded_in_view;
  int candidate_cells = 0;  // inside a candidate's box
  // Probability that the target is in Ω and was missed by this look: sum p (1 - d) over the cells
  // that can hold it, before renormalisation.
  double missed_mass = 1.0;
  double best_candidate_posterior = 0.0;
  int best_candidate = -1;  // index into the observation's objects, or -1
};

// Occluded-area detection and Bayes update after one look (paper sections 3.2 and 3.3). For each
// cell: inside a registered box -> p = 0; in view and range, not hidden by a registered box
// (fast occlusion map), and its line of sight meets the context's plane on bare surface seen in
// this look, on a registered box, or beyond the context -> seen: p <- p (1 - d); otherwise
// occluded -> p kept. Then p is renormalised; a candidate (target_posterior > 0, not confirmed)
// takes its posterior as the mass of the cells inside its box, the rest share 1 - posterior.
// Contexts without seen-surface points count every unhidden cell in view as seen.
// p stays a distribution; when no cell can hold the target any more, p is left unchanged and
// missed_mass is 0.
LookSummary ApplyLook(const SceneObservation& observation, const std::vector<double>& d,
                      const ObjectRegistry& registry, const OcclusionMap& occlusion,
                      const CameraModel& camera, SearchSpace* space);

}  // namespace cogrec::search
