# The export set cairnTargets (every cairn_add_library target; the internal wrappers too in a
# static build) and the package files find_package(cairn) reads.
include(CMakePackageConfigHelpers)
install(EXPORT cairnTargets NAMESPACE cairn:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cairn
        COMPONENT development)
# cairnConfig.cmake finds what the exported targets link: the public dependencies always, the
# private ones too when the libraries are static (their users link them).
if(BUILD_SHARED_LIBS)
  set(CAIRN_STATIC_LIBRARIES OFF)
else()
  set(CAIRN_STATIC_LIBRARIES ON)
endif()
configure_package_config_file(cmake/cairnConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/cairnConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cairn)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/cairnConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/cairnConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/cairnConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/cairn COMPONENT development)
