#pragma once

// One rendered look at a catalogue object alone on the room's first table, the lights scaled:
// the frames the adaptive-confidence tests measure.
#include <cmath>
#include <string>

#include <Eigen/Core>

#include "sim/test_bench.h"
#include "sim/world_config.h"
#include "training/solo_views.h"

namespace cogrec::recognition::testing {

// The base stands `distance_m` from the table centre at `azimuth_rad` about +z of W (0 toward
// the robot's start), facing the centre, the camera tilted onto a point `aim_height_m` above
// the table top.
inline sim::SimFrame CaptureSolo(const sim::WorldConfig& room, const std::string& object,
                                 double light_scale, double distance_m, double azimuth_rad,
                                 unsigned seed, double aim_height_m = 0.08) {
  sim::TestBenchOptions options;
  options.seed = seed;
  sim::TestBench bench(training::SoloWorld(room, object, light_scale, seed), options);
  const sim::TableConfig& table = bench.world().tables.front();
  const Eigen::Vector3d p_WTarget(table.center_m[0], table.center_m[1],
                                  table.size_m[2] + aim_height_m);
  const double azimuth = azimuth_rad + std::atan2(room.robot.start_y_m - p_WTarget.y(),
                                                  room.robot.start_x_m - p_WTarget.x());
  const BasePose2d base{p_WTarget.x() + distance_m * std::cos(azimuth),
                        p_WTarget.y() + distance_m * std::sin(azimuth), azimuth + M_PI};
  return bench.Capture(base, 0.0,
                       training::TiltOnto(bench.robot(), base.ToTransform(), p_WTarget));
}

}  // namespace cogrec::recognition::testing
