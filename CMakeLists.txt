cmake_minimum_required(VERSION 3.22)
project(cairn VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BUILD_SHARED_LIBS "Build shared libraries" ON)
option(CAIRN_BUILD_TESTS "Build the GoogleTest suite" ON)
option(CAIRN_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(CAIRN_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)
if(CAIRN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  # Under ASan, Eigen switches dynamic matrices to its own aligned malloc (it stops trusting
  # glibc's 16-byte alignment). The Debian libraries (OMPL, FCL, PCL) keep plain malloc, and their
  # inline Eigen code binds to ours at run time: OMPL then frees with free() what our copy
  # allocated with the handmade allocator ("attempting free on address which was not malloc()-ed"
  # in ~RealVectorRandomLinearProjectionEvaluator). Keep plain malloc, as the libraries do.
  add_compile_definitions(EIGEN_MALLOC_ALREADY_ALIGNED=1)
endif()

include(GNUInstallDirs)
include(cmake/Dependencies.cmake)

add_subdirectory(core)
add_subdirectory(perception)
add_subdirectory(synthetic)
add_subdirectory(reasoning)
add_subdirectory(planner)
add_subdirectory(checker)
add_subdirectory(pipeline)
add_subdirectory(eval)
add_subdirectory(idl)
add_subdirectory(dds)
add_subdirectory(recording)
add_subdirectory(apps)

if(CAIRN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CAIRN_BUILD_BENCH)
  add_subdirectory(bench)
endif()

include(cmake/Install.cmake)
