# cmake --install into a temporary prefix, then a tiny consumer project built against it.
add_test(NAME install_consumer_test
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.sh ${CMAKE_BINARY_DIR} ${PROJECT_SOURCE_DIR})
set_tests_properties(install_consumer_test PROPERTIES LABELS "install;slow")
