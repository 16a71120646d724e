# CPack: Debian packages of an install (`cpack -G DEB` in the build folder, scripts/package_test.sh):
#   cairn      the programs (bin/), the shared libraries and share/cairn/cairn_qos.xml; Depends
#              found by dpkg-shlibdeps from the ELF files (Debian's libpcl-*, libfastrtps2.9, ...)
#   cairn-dev  headers, CMake package files (find_package(cairn)) and, in a static build, the
#              libraries; Depends on cairn and the -dev packages cairnConfig.cmake finds
set(CPACK_PACKAGE_NAME cairn)
set(CPACK_PACKAGE_VENDOR "cairn")
set(CPACK_PACKAGE_CONTACT "cairn maintainers <cairn@localhost>")
set(CPACK_PACKAGE_DESCRIPTION_SUMMARY
    "probabilistic object primitives, support relations and grasp schedules for clearing a table")
set(CPACK_PACKAGING_INSTALL_PREFIX /usr)
set(CPACK_GENERATOR DEB)
set(CPACK_DEB_COMPONENT_INSTALL ON)
set(CPACK_COMPONENTS_ALL runtime development)
set(CPACK_DEBIAN_FILE_NAME DEB-DEFAULT)
set(CPACK_DEBIAN_PACKAGE_SECTION science)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_NAME cairn)
set(CPACK_DEBIAN_RUNTIME_PACKAGE_SHLIBDEPS ON)
set(CPACK_DEBIAN_DEVELOPMENT_PACKAGE_NAME cairn-dev)
set(CPACK_DEBIAN_DEVELOPMENT_PACKAGE_SECTION libdevel)
set(CPACK_DEBIAN_DEVELOPMENT_PACKAGE_DEPENDS
    "cairn (= ${PROJECT_VERSION}), libeigen3-dev, nlohmann-json3-dev, libfastrtps-dev, libfastcdr-dev")
if(NOT BUILD_SHARED_LIBS)
  string(APPEND CPACK_DEBIAN_DEVELOPMENT_PACKAGE_DEPENDS
         ", libpcl-dev, libfcl-dev, libompl-dev, coinor-libclp-dev, libbullet-dev, pkg-config")
endif()
# cpack (and `make install`) take what is built instead of building every target first: CI
# packages after scripts/test.sh built everything; elsewhere build the programs first.
set(CMAKE_SKIP_INSTALL_ALL_DEPENDENCY ON)
include(CPack)
