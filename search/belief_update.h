#pragma once

#include <string>
#include <vector>

#include "core/scene_observation.h"
#include "search/camera_model.h"
#include "search/occlusion.h"
#include "search/search_space.h"
#include "search/search_world.h"

namespace cogrec::search {

// The boxes registered from recognition so far (paper section 3.3), one per physical object: a new
// observation of an object replaces the registered boxes of earlier looks it overlaps (one holds
// the other's centre); the objects of one look all stay.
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

// How a look's "not the target" registrations weigh on the belief.
struct BeliefParams {
  // A cell inside a box registered as not the target keeps max(target posterior, this) of its
  // probability: recognition can be wrong (a target glued into a neighbour's segment), so no
  // registration rules a cell out for good. In (0, 1).
  double not_target_floor = 0.05;

  bool IsValid(std::string* error) const;
};

// Per cell of `space`, the share of its probability that the current registry leaves it, in
// (0, 1]: inside boxes registered as not the target (ObservedObject::candidate false), the
// smallest max(target_posterior, not_target_floor) among them; 1 elsewhere, and inside a box
// registered as a candidate (its cells are the candidate's, whatever older box overlaps them).
std::vector<double> RegistryFactors(const ObjectRegistry& registry, const SearchSpace& space,
                                    const BeliefParams& params);

// How the last look classified the cells of Ω.
struct LookSummary {
  int seen_empty = 0;       // in view, not hidden, their line of sight reached observed surface
  int inside_objects = 0;   // inside a box registered as not the target: lowered, not looked at
  int occluded = 0;         // neither: keep their (renormalised) probability
  // The occluded cells that are in the camera's field of view and range: the occluded area this
  // look found (paper section 3.3), as indices into the search space.
  std::vector<int> occluded_in_view;
  int candidate_cells = 0;  // inside a candidate's box
  // Probability that the target is in Ω and was missed by this look: sum p (1 - d) over the cells
  // that can hold it (those inside not-the-target boxes with their lowered p, unchanged), before
  // renormalisation.
  double missed_mass = 1.0;
  double best_candidate_posterior = 0.0;
  int best_candidate = -1;  // index into the observation's objects, or -1
};

// Occluded-area detection and Bayes update after one look (paper sections 3.2 and 3.3), on the
// belief from the looks (SearchSpace::look_p) seen through the current registry: for each cell,
// q = look_p f with f = RegistryFactors. Inside a box registered as not the target -> q kept (the
// registration is that look's evidence, in f); in view and range, not hidden by a registered box
// (fast occlusion map), and its line of sight meets the context's plane on bare surface seen in
// this look, on a registered box, or beyond the context -> seen: q <- q (1 - d); otherwise
// occluded -> q kept. Then q is renormalised into p; a candidate of this look (candidate, not
// confirmed) takes its target posterior as the mass of the cells inside its box, the rest share
// 1 - posterior. look_p becomes p / f, so that the next look, with the registry it then has,
// starts again from the looks' evidence. Contexts without seen-surface points count every unhidden
// cell in view as seen. p stays a distribution and no cell reaches 0 by registration; when no
// cell can hold the target any more, p is left unchanged and missed_mass is 0.
LookSummary ApplyLook(const SceneObservation& observation, const std::vector<double>& d,
                      const ObjectRegistry& registry, const OcclusionMap& occlusion,
                      const CameraModel& camera, SearchSpace* space,
                      const BeliefParams& params = {});

}  // namespace cogrec::search
