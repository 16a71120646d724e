# All dependencies are Debian 12 packages installed by scripts/setup.sh.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

# PCL: VTK is not needed and makes configuration slow.
set(CMAKE_DISABLE_FIND_PACKAGE_VTK ON)
find_package(PCL 1.13 REQUIRED QUIET
  COMPONENTS common io sample_consensus segmentation features search kdtree filters surface)
set(CMAKE_DISABLE_FIND_PACKAGE_VTK OFF)
add_library(cairn_pcl INTERFACE)
target_include_directories(cairn_pcl SYSTEM INTERFACE ${PCL_INCLUDE_DIRS})
target_link_libraries(cairn_pcl INTERFACE ${PCL_LIBRARIES})
target_compile_definitions(cairn_pcl INTERFACE ${PCL_DEFINITIONS})
cairn_internal_target(cairn_pcl)

find_package(fcl REQUIRED)

# OMPL ships no imported target: wrap its variables (only planner/ .cpp files use it, PRIVATE).
find_package(ompl REQUIRED)
add_library(cairn_ompl INTERFACE)
target_include_directories(cairn_ompl SYSTEM INTERFACE ${OMPL_INCLUDE_DIRS})
target_link_libraries(cairn_ompl INTERFACE ${OMPL_LIBRARIES})
cairn_internal_target(cairn_ompl)

# Fast DDS: only the DDS edge (idl/, dds/, apps/) links it; targets fastcdr and fastrtps.
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)

find_package(PkgConfig REQUIRED)
pkg_check_modules(CLP REQUIRED IMPORTED_TARGET clp)

find_package(Bullet REQUIRED)
# Bullet is used in double precision only (target cairn_bullet_double in synthetic/); mixing
# in the single-precision libraries would clash at link time (same symbols, other layouts).

if(CAIRN_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(CAIRN_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
