# libFuzzer targets of cairn's readers (docs/fuzzing.md). Configured with clang and
# -DCAIRN_FUZZ=ON (scripts/fuzz.sh), which also builds every library with ASan + UBSan and
# libFuzzer's coverage instrumentation; only the libraries a target links are built.
set(CAIRN_FUZZ_TARGETS
  "pcd=cairn::perception"
  "scene_json=cairn::perception"
  "graph_json=cairn::reasoning"
  "plan_json=cairn::reasoning"
  "schedule_json=cairn::planner"
  "config_json=cairn::components"
  "recording=cairn::recording"
  "dds_graph=cairn::dds"
  "dds_cloud=cairn::dds"
  "dds_request=cairn::dds"
  "schedule_intake=cairn::checker"
)
set(CAIRN_FUZZ_TARGET_NAMES "")
foreach(entry ${CAIRN_FUZZ_TARGETS})
  string(REPLACE "=" ";" parts ${entry})
  list(GET parts 0 name)
  list(GET parts 1 lib)
  add_executable(fuzz_${name} ${name}_fuzzer.cpp)
  target_link_libraries(fuzz_${name} PRIVATE ${lib})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  list(APPEND CAIRN_FUZZ_TARGET_NAMES fuzz_${name})
endforeach()

# The seed corpora: `cairn_fuzz_seeds OUT` writes OUT/<target>/ (nothing is committed).
add_executable(cairn_fuzz_seeds make_seeds.cpp)
target_link_libraries(cairn_fuzz_seeds PRIVATE cairn::recording cairn::checker cairn::synthetic)
target_include_directories(cairn_fuzz_seeds PRIVATE ${PROJECT_SOURCE_DIR}/tests)

add_custom_target(cairn_fuzz DEPENDS ${CAIRN_FUZZ_TARGET_NAMES} cairn_fuzz_seeds)
