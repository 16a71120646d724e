# Interop with another DDS vendor (issue 22): cyclone_peer, an Eclipse Cyclone DDS program in C
# whose types idlc generates from cairn's IDL (idl/dds), and interop_test, which runs it against
# cairn's components. CTest label "network". Without Cyclone DDS (scripts/setup.sh installs
# cyclonedds-dev and cyclonedds-tools) neither is built.
find_package(CycloneDDS CONFIG QUIET)
find_program(CYCLONE_IDLC idlc)
if(NOT CycloneDDS_FOUND OR NOT CYCLONE_IDLC)
  message(STATUS "interop tests: Cyclone DDS (cyclonedds-dev, cyclonedds-tools) not found; not built")
  return()
endif()
enable_language(C)

# idlc per IDL file into ${out}/<pkg>/msg/<Name>.{c,h}. -f case-sensitive: constants such as
# PointField_Constants::INT8 differ from the keyword int8 only in case. -t: no XTypes type
# information (Fast DDS 2.9 matches by type name).
set(root ${PROJECT_SOURCE_DIR}/idl/dds)
set(out ${CMAKE_CURRENT_BINARY_DIR}/idlc)
file(GLOB_RECURSE idls RELATIVE ${root} CONFIGURE_DEPENDS ${root}/*.idl)
file(GLOB_RECURSE all_idls CONFIGURE_DEPENDS ${root}/*.idl)
set(generated)
foreach(idl ${idls})
  get_filename_component(name ${idl} NAME_WE)
  get_filename_component(dir ${idl} DIRECTORY)
  add_custom_command(
    OUTPUT ${out}/${dir}/${name}.c ${out}/${dir}/${name}.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${out}/${dir}
    COMMAND ${CYCLONE_IDLC} -f case-sensitive -Wno-implicit-extensibility -t -I ${root}
            -o ${out}/${dir} ${root}/${idl}
    DEPENDS ${all_idls}
    COMMENT "idlc ${idl}"
    VERBATIM)
  list(APPEND generated ${out}/${dir}/${name}.c)
endforeach()

add_executable(cyclone_peer cyclone_peer.c ${generated})
target_include_directories(cyclone_peer PRIVATE ${out} ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cyclone_peer PRIVATE CycloneDDS::ddsc)
set_target_properties(cyclone_peer PROPERTIES C_STANDARD 99 C_EXTENSIONS ON)

add_library(cairn_interop_support STATIC cloud_file.cpp message_json.cpp)
target_link_libraries(cairn_interop_support PUBLIC cairn_test_support cairn::dds cairn::synthetic)
target_compile_definitions(cairn_interop_support PUBLIC CAIRN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The cloud file of the synthetic test scene or a PCD (scripts/cloud_stream_measure.sh).
add_executable(write_cloud_file write_cloud_file.cpp)
target_link_libraries(write_cloud_file PRIVATE cairn_interop_support)

add_executable(interop_test interop_test.cpp)
target_link_libraries(interop_test PRIVATE cairn_interop_support GTest::gtest_main)
target_compile_definitions(interop_test PRIVATE CAIRN_CYCLONE_PEER="$<TARGET_FILE:cyclone_peer>")
add_dependencies(interop_test cyclone_peer cairn-perception cairn-reasoning cairn-planner)
gtest_discover_tests(interop_test DISCOVERY_TIMEOUT 60 PROPERTIES
  LABELS network RUN_SERIAL TRUE
  ENVIRONMENT "CAIRN_BIN_DIR=${PROJECT_BINARY_DIR}/apps")
