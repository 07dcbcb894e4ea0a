# Tests mirror the source tree: tests/core for core/, tests/sim for sim/, ...
# Labels: `slow` (renders or simulates for more than a few seconds), `real_data` (reads ../shared),
# `fakenect` (replays a Kinect dump through Debian's fakenect).
add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(search)
add_subdirectory(recognition)
add_subdirectory(sensor_stats)
add_subdirectory(errand)
add_subdirectory(training)
add_subdirectory(study)
add_subdirectory(app)
add_subdirectory(hw)
