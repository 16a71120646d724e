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
# The linker. gold (binutils, installed with build-essential) links cairn's libraries and test
# programs with a fraction of GNU ld's CPU time (user+sys: checker_test 0.86 -> 0.08 s,
# libcairn_perception.so 1.71 -> 0.72 s; lld: 0.11 and 0.35 s); empty: the compiler's default.
set(CAIRN_LINKER gold CACHE STRING "linker for -fuse-ld= (gold, lld, bfd; empty: the default)")
if(CAIRN_LINKER)
  include(CheckLinkerFlag)
  check_linker_flag(CXX -fuse-ld=${CAIRN_LINKER} CAIRN_LINKER_${CAIRN_LINKER}_WORKS)
  if(CAIRN_LINKER_${CAIRN_LINKER}_WORKS)
    add_link_options(-fuse-ld=${CAIRN_LINKER})
  else()
    message(STATUS "cairn: -fuse-ld=${CAIRN_LINKER} does not work here; using the default linker")
  endif()
endif()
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

# libFuzzer targets (fuzz/, docs/fuzzing.md): clang only; every library gets the fuzzer's coverage.
option(CAIRN_FUZZ "Build the libFuzzer targets in fuzz/ (clang, with CAIRN_SANITIZE)" OFF)
if(CAIRN_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

include(GNUInstallDirs)
# Installed programs and libraries find cairn's libraries relative to themselves (bin/../lib,
# lib/../lib), wherever the install prefix is; the build tree keeps its own build RPATH.
file(RELATIVE_PATH _cairn_bin_to_lib ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR})
set(CMAKE_INSTALL_RPATH "$ORIGIN/${_cairn_bin_to_lib}")
include(cmake/CairnLibrary.cmake)
include(cmake/Dependencies.cmake)

add_subdirectory(core)
add_subdirectory(perception)
add_subdirectory(synthetic)
add_subdirectory(reasoning)
add_subdirectory(planner)
add_subdirectory(checker)
add_subdirectory(pipeline)
add_subdirectory(eval)
add_subdirectory(report)
add_subdirectory(idl)
add_subdirectory(dds)
add_subdirectory(components)
add_subdirectory(recording)
add_subdirectory(apps)

if(CAIRN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(CAIRN_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(CAIRN_FUZZ)
  add_subdirectory(fuzz)
endif()

include(cmake/Install.cmake)
include(cmake/Package.cmake)
