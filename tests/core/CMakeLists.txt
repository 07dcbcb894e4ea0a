cogrec_add_test(NAME yaml_reader_test SOURCES yaml_reader_test.cc LIBS cogrec_yaml)
cogrec_add_test(NAME atomic_output_test SOURCES atomic_output_test.cc LIBS cogrec_core)
cogrec_add_test(NAME depth_registration_test SOURCES depth_registration_test.cc LIBS cogrec_core)

# The RobotBackend contract suite, instantiated by each backend's test binary
# (tests/sim/sim_backend_contract_test.cc, tests/hw/ros_backend_contract_test.cc).
add_library(cogrec_test_backend_contract OBJECT robot_backend_contract.cc)
target_include_directories(cogrec_test_backend_contract PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cogrec_test_backend_contract PUBLIC cogrec_core GTest::gtest)
