# Tests mirror the source tree: tests/core for core/, tests/sim for sim/, ...
# Labels: `slow` (renders or simulates for more than a few seconds), `real_data` (reads ../shared),
# `fakenect` (replays a Kinect dump through Debian's fakenect), `ros` (a ROS master and a test robot),
# `install` (an installed tree and a consumer project), `determinism` (the same input repeated, on
# both GL contexts and with one or two study workers: byte-identical results, timings aside).
add_subdirectory(core)
add_subdirectory(frame_io)
add_subdirectory(sim)
add_subdirectory(search)
add_subdirectory(recognition)
add_subdirectory(sensor_stats)
add_subdirectory(errand)
add_subdirectory(training)
add_subdirectory(study)
add_subdirectory(app)
add_subdirectory(hw)
add_subdirectory(install)
