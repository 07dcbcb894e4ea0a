# The cognitive errand loop (issue 5): scenarios, and the loop that shares what recognition sees
# with the search. It talks to the robot only through core/robot_backend.h.
add_library(cogrec_errand
  scenario.cc
)
target_include_directories(cogrec_errand PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cogrec_errand PUBLIC cogrec_core cogrec_search cogrec_sim)
