add_executable(cairn
  cairn/main.cpp
  cairn/common.cpp
  cairn/option_checks.cpp
  cairn/fit_command.cpp
  cairn/eval_seg_command.cpp
  cairn/synth_command.cpp
  cairn/eval_command.cpp
  cairn/analyze_command.cpp
  cairn/schedule_command.cpp
  cairn/plan_command.cpp
  cairn/bringup_command.cpp
)
target_link_libraries(cairn PRIVATE cairn::core cairn::perception cairn::reasoning cairn::eval cairn::synthetic CLI11::CLI11 Threads::Threads)
target_link_libraries(cairn PRIVATE cairn::planner cairn::pipeline)
install(TARGETS cairn COMPONENT runtime)

# Makes examples/scene.pcd (see the file comment); not installed.
add_executable(cairn_make_example tools/make_example_scene.cpp)
target_link_libraries(cairn_make_example PRIVATE cairn::core cairn::perception cairn::synthetic)

# DDS components (cairn::components). Each is one process; `cairn bringup` runs them in one.
add_library(cairn_component_cli STATIC dds/component_cli.cpp)
target_link_libraries(cairn_component_cli PUBLIC cairn::components CLI11::CLI11)
add_executable(cairn-perception cairn-perception/main.cpp)
target_link_libraries(cairn-perception PRIVATE cairn_component_cli)
add_executable(cairn-reasoning cairn-reasoning/main.cpp)
target_link_libraries(cairn-reasoning PRIVATE cairn_component_cli)
install(TARGETS cairn-perception cairn-reasoning COMPONENT runtime)
add_executable(cairn-planner cairn-planner/main.cpp)
target_link_libraries(cairn-planner PRIVATE cairn_component_cli)
install(TARGETS cairn-planner COMPONENT runtime)
target_link_libraries(cairn PRIVATE cairn_component_cli)
target_compile_definitions(cairn PRIVATE CAIRN_EXAMPLE_SCENE="${PROJECT_SOURCE_DIR}/examples/scene.pcd")

# Offline plan checks and recording (cairn check-plan, cairn record, cairn replay).
target_sources(cairn PRIVATE cairn/check_plan_command.cpp cairn/record_command.cpp cairn/replay_command.cpp)
target_link_libraries(cairn PRIVATE cairn::checker cairn::recording)

# The pages a person looks at (cairn report).
target_sources(cairn PRIVATE cairn/report_command.cpp)
target_link_libraries(cairn PRIVATE cairn::report)
set_source_files_properties(cairn/report_command.cpp PROPERTIES COMPILE_DEFINITIONS CAIRN_VERSION="${PROJECT_VERSION}")
# Digests of what the PCD reader makes of files (scripts/compare_pcd_loads.sh); not installed.
add_executable(cairn_pcd_digest tools/pcd_digest.cpp)
target_link_libraries(cairn_pcd_digest PRIVATE cairn::perception)
# Clearing trials (cairn trial).
target_sources(cairn PRIVATE cairn/trial_command.cpp)
target_link_libraries(cairn PRIVATE cairn::eval)
