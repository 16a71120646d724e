# A project outside cairn that uses an installed cairn as any other project would
# (scripts/consumer_test.sh builds it against a temporary install prefix). Not part of cairn's
# own build.
cmake_minimum_required(VERSION 3.22)
project(cairn_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(cairn REQUIRED)

add_executable(cairn_consumer main.cpp)
target_link_libraries(cairn_consumer PRIVATE cairn::perception cairn::reasoning cairn::planner)
