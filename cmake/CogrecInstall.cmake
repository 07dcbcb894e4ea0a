# `cmake --install build [--prefix DIR]`: the libraries a robot's own code links (cogrec_core,
# cogrec_search, cogrec_recognition), their public headers under include/cogrec, and a package
# configuration, so that a consumer does find_package(cogrec) and links cogrec::search and
# cogrec::recognition (tests/install/consumer is such a project). cogrec_yaml comes along because
# the static cogrec::search links it (privately: link only, no yaml-cpp in search's interface).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(COGREC_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/cogrec)
set_target_properties(cogrec_core PROPERTIES EXPORT_NAME core)
set_target_properties(cogrec_search PROPERTIES EXPORT_NAME search)
set_target_properties(cogrec_recognition PROPERTIES EXPORT_NAME recognition)
set_target_properties(cogrec_yaml PROPERTIES EXPORT_NAME yaml)
install(TARGETS cogrec_core cogrec_yaml cogrec_search cogrec_recognition EXPORT cogrecTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
foreach(folder core search recognition)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${folder}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/cogrec/${folder}
    FILES_MATCHING PATTERN "*.h")
endforeach()
install(EXPORT cogrecTargets NAMESPACE cogrec:: DESTINATION ${COGREC_INSTALL_CMAKEDIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/cogrecConfig.cmake.in
  ${CMAKE_BINARY_DIR}/cogrecConfig.cmake INSTALL_DESTINATION ${COGREC_INSTALL_CMAKEDIR})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/cogrecConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/cogrecConfig.cmake ${CMAKE_BINARY_DIR}/cogrecConfigVersion.cmake
  DESTINATION ${COGREC_INSTALL_CMAKEDIR})
