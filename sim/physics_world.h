#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/pose.h"
#include "sim/catalogue.h"
#include "sim/mesh.h"
#include "sim/world_config.h"

namespace cogrec::sim {

// An object after the world has settled: where it rests, and the label id the renderer gives it.
struct SettledObject {
  std::string name;   // instance name from the world file
  std::string model;  // catalogue entry
  int label_id = 0;   // 1-based, in world-file order
  RigidTransform X_WO = RigidTransform::Identity();  // model frame (base centre) in the world
};

struct SettleReport {
  int steps = 0;         // 240 Hz steps until every object came to rest, over all rounds
  int replacements = 0;  // objects re-placed after falling off or interpenetrating
  double max_penetration_m = 0.0;  // deepest contact between objects at the end
};

// One straight base motion on the bench: reached, or stopped before what it would hit.
struct BaseMotion {
  bool reached = false;
  BasePose2d final_pose;  // the goal when reached, the last free pose otherwise
  std::string message;
};

// The Bullet world of the bench: a static room (floor, four walls) and tables, and dynamic
// objects with convex-hull collision shapes from their meshes. Construction drops every object in
// its placement (fixed pose or random spot in its region, drawn from the world seed), steps until
// all sleep and re-places any that fell off the table or interpenetrate; the same seed gives the
// same settled poses bit for bit.
class PhysicsWorld {
 public:
  // `meshes` maps model names to their meshes. The robot is a cylinder of `robot_radius_m` from
  // the floor to `robot_height_m` [m]: pass the full height (RobotModel::height_m()) so that the
  // mast and head count, not just the base. Throws InputError when an object cannot be placed (its
  // fixed spot or region is off the table, its region has no free spot, a fixed object falls off,
  // topples or interpenetrates, or an object keeps doing so after repeated re-placement).
  PhysicsWorld(const WorldConfig& world, const Catalogue& catalogue,
               const std::map<std::string, Mesh>& meshes, double robot_radius_m,
               double robot_height_m);
  ~PhysicsWorld();
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;

  const std::vector<SettledObject>& objects() const { return objects_; }
  const SettleReport& settle_report() const { return report_; }

  // True when the robot's cylinder at `pose` touches a wall, a table or an object (or leaves the
  // room); the floor does not count.
  bool BaseCollides(const BasePose2d& pose) const;

  // Moves the base kinematically from `from` to `goal`: straight line in steps of at most 1 cm,
  // then turns in place. Stops before the first pose that collides (reached false), with the
  // last free pose and a message naming what it would hit and the base position where.
  BaseMotion MoveBase(const BasePose2d& from, const BasePose2d& goal) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<SettledObject> objects_;
  SettleReport report_;
};

}  // namespace cogrec::sim
