# Test labels, one per test program: `ctest -L unit` (in-process, seconds), `-L process` (runs the
# cairn programs of the build), `-L network` (DDS participants: components, security, network
# namespaces, recordings), `-L data` (whole mOSD dataset from ../shared, skipped without it). A
# program not listed here is a unit test; cairn_add_test(... LABELS X) overrides the lists. A test
# suite named *Mosd (TEST(SceneLoaderMosd, ...)) reads the whole dataset: it is labelled data
# whatever its program's label, so that `ctest -L unit` stays short.
set(CAIRN_PROCESS_TESTS lp_failure_test plan_command_test synth_command_test eval_command_test
    check_plan_command_test fit_analyze_command_test object_limit_command_test)
set(CAIRN_NETWORK_TESTS dds_guarded_type_test dds_components_test dds_shared_participant_test
    dds_planner_component_test dds_two_hosts_test dds_security_test dds_bringup_security_test
    record_replay_test)
set(CAIRN_DATA_TESTS perception_fit_mosd_test)

# cairn_add_test(NAME SOURCES ... LIBS ... [LABELS ...]): one GoogleTest executable, discovered by
# CTest, labelled as above. Tests run with the source tree's examples/ and ../shared (when
# present) reachable through CAIRN_SOURCE_DIR and CAIRN_SHARED_DIR.
function(cairn_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT T_LABELS)
    if(name IN_LIST CAIRN_NETWORK_TESTS)
      set(T_LABELS network)
    elseif(name IN_LIST CAIRN_PROCESS_TESTS)
      set(T_LABELS process)
    elseif(name IN_LIST CAIRN_DATA_TESTS)
      set(T_LABELS data)
    else()
      set(T_LABELS unit)
    endif()
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    CAIRN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    CAIRN_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "-*Mosd.*" PROPERTIES
    ENVIRONMENT "CAIRN_BIN_DIR=${PROJECT_BINARY_DIR}/apps" LABELS "${T_LABELS}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "*Mosd.*" PROPERTIES
    ENVIRONMENT "CAIRN_BIN_DIR=${PROJECT_BINARY_DIR}/apps" LABELS data)
endfunction()

# The shared test fixtures: the scene, plan and CLI fixture headers of tests/*/ and the process
# harness of the DDS tests (dds/process_harness.h), built once.
add_library(cairn_test_support STATIC dds/process_harness.cpp)
target_include_directories(cairn_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(cairn_test_support PUBLIC cairn::components cairn::synthetic)
target_compile_definitions(cairn_test_support PRIVATE
  CAIRN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  CAIRN_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")

cairn_add_test(core_test SOURCES core/primitive_test.cpp core/json_test.cpp core/process_memory_test.cpp LIBS cairn::core)
cairn_add_test(support_metrics_test SOURCES eval/support_metrics_test.cpp LIBS cairn::eval)
cairn_add_test(contact_detector_test SOURCES reasoning/contact_detector_test.cpp LIBS cairn::reasoning)
cairn_add_test(equilibrium_check_test SOURCES reasoning/equilibrium_check_test.cpp LIBS cairn::reasoning)
cairn_add_test(equilibrium_relaxation_test SOURCES reasoning/equilibrium_relaxation_test.cpp LIBS cairn::reasoning)
cairn_add_test(support_analysis_test SOURCES reasoning/support_analysis_test.cpp LIBS cairn::reasoning)
cairn_add_test(support_graph_test SOURCES reasoning/support_graph_test.cpp LIBS cairn::reasoning)
cairn_add_test(sample_edge_sets_test SOURCES reasoning/sample_edge_sets_test.cpp reasoning/preconditions_test.cpp LIBS cairn::reasoning)
cairn_add_test(lp_failure_test SOURCES reasoning/lp_failure_test.cpp LIBS cairn::reasoning cairn::synthetic cairn_test_support)
add_dependencies(lp_failure_test cairn)
cairn_add_test(support_mapping_test SOURCES eval/support_mapping_test.cpp LIBS cairn::eval)
cairn_add_test(synthetic_renderer_test SOURCES synthetic/renderer_test.cpp LIBS cairn::synthetic)
cairn_add_test(removal_plan_test SOURCES reasoning/removal_plan_test.cpp LIBS cairn::reasoning)
cairn_add_test(removal_planner_test SOURCES reasoning/removal_search_test.cpp reasoning/removal_planner_test.cpp LIBS cairn::reasoning cairn::synthetic cairn_test_support)
cairn_add_test(plan_command_test SOURCES apps/plan_command_test.cpp LIBS cairn::reasoning cairn::synthetic cairn_test_support)
add_dependencies(plan_command_test cairn)
cairn_add_test(synthetic_physics_test SOURCES synthetic/physics_test.cpp LIBS cairn::synthetic)
cairn_add_test(perception_io_test SOURCES perception/pcd_io_test.cpp perception/table_fitter_test.cpp perception/scene_loader_test.cpp LIBS cairn::perception cairn_pcl)
cairn_add_test(perception_fit_test SOURCES perception/primitive_fitter_test.cpp perception/state_alignment_test.cpp perception/primitive_distribution_test.cpp perception/probabilistic_scene_test.cpp
  perception/selection_test.cpp LIBS cairn::perception cairn::synthetic)
target_include_directories(perception_fit_test PRIVATE ${PROJECT_SOURCE_DIR}/perception/src)
cairn_add_test(perception_normals_test SOURCES perception/normal_estimation_test.cpp LIBS cairn::perception)
target_include_directories(perception_normals_test PRIVATE ${PROJECT_SOURCE_DIR}/perception/src)
cairn_add_test(perception_segmentation_test SOURCES perception/segmentation_test.cpp LIBS cairn::perception cairn::eval cairn::synthetic)
cairn_add_test(synthetic_scene_generator_test SOURCES synthetic/scene_generator_test.cpp LIBS cairn::synthetic)
cairn_add_test(synth_command_test SOURCES apps/synth_command_test.cpp LIBS cairn::eval cairn::perception cairn_test_support)
add_dependencies(synth_command_test cairn)
cairn_add_test(eval_command_test SOURCES apps/eval_command_test.cpp LIBS cairn::perception cairn::synthetic cairn_test_support)
add_dependencies(eval_command_test cairn)
cairn_add_test(planner_test
  SOURCES planner/grasp_scheduler_test.cpp planner/hand_model_test.cpp planner/grasp_candidate_test.cpp
          planner/grasp_schedule_test.cpp planner/motion_planner_test.cpp planner/gravity_default_test.cpp
  LIBS cairn::planner cairn::synthetic cairn_test_support fcl)
cairn_add_test(dds_conversion_test SOURCES dds/conversion_test.cpp LIBS cairn::dds)
cairn_add_test(dds_graph_wire_test SOURCES dds/graph_wire_test.cpp LIBS cairn::dds)
cairn_add_test(dds_guarded_type_test SOURCES dds/guarded_type_test.cpp LIBS cairn::dds cairn::synthetic cairn_test_support)
cairn_add_test(dds_msg_idl_sync_test SOURCES dds/msg_idl_sync_test.cpp)
cairn_add_test(dds_components_test SOURCES dds/components_test.cpp LIBS cairn::dds cairn::synthetic cairn_test_support)
add_dependencies(dds_components_test cairn-perception cairn-reasoning)
cairn_add_test(dds_shared_participant_test SOURCES dds/shared_participant_test.cpp
  LIBS cairn::dds cairn::synthetic cairn_test_support)
cairn_add_test(dds_planner_component_test SOURCES dds/planner_component_test.cpp
  LIBS cairn::dds cairn::synthetic cairn_test_support)
add_dependencies(dds_planner_component_test cairn-perception cairn-reasoning cairn-planner)
cairn_add_test(checker_test SOURCES checker/plan_checker_test.cpp LIBS cairn::checker cairn_test_support)
cairn_add_test(recording_file_test SOURCES recording/recording_file_test.cpp LIBS cairn::recording cairn::checker cairn::synthetic cairn_test_support)
cairn_add_test(check_plan_command_test SOURCES apps/check_plan_command_test.cpp LIBS cairn::recording cairn::checker cairn::synthetic cairn_test_support)
add_dependencies(check_plan_command_test cairn)
cairn_add_test(record_replay_test SOURCES recording/record_replay_test.cpp LIBS cairn::recording cairn::checker cairn::synthetic cairn_test_support)
add_dependencies(record_replay_test cairn)
cairn_add_test(perception_fit_mosd_test SOURCES perception/fit_mosd_test.cpp LIBS cairn::perception)
cairn_add_test(removal_rendered_test SOURCES reasoning/removal_rendered_test.cpp LIBS cairn::reasoning cairn::perception cairn::synthetic cairn_test_support)
cairn_add_test(perception_degenerate_test SOURCES perception/fitter_degenerate_test.cpp LIBS cairn::perception)
cairn_add_test(fit_analyze_command_test SOURCES apps/fit_analyze_command_test.cpp LIBS cairn::perception cairn::synthetic cairn_test_support)
add_dependencies(fit_analyze_command_test cairn)
cairn_add_test(object_limit_command_test SOURCES apps/object_limit_command_test.cpp LIBS cairn::perception cairn::synthetic cairn_test_support)
add_dependencies(object_limit_command_test cairn)
# Issue 7, tests 5 and 7: two hosts (network namespaces) and DDS Security, real processes.
cairn_add_test(dds_two_hosts_test SOURCES dds/two_hosts_test.cpp LIBS cairn::dds cairn::synthetic cairn_test_support)
add_dependencies(dds_two_hosts_test cairn-perception cairn-reasoning)
cairn_add_test(dds_security_test SOURCES dds/security_test.cpp LIBS cairn::dds cairn::synthetic cairn_test_support)
add_dependencies(dds_security_test cairn-perception cairn-reasoning cairn-planner)
cairn_add_test(dds_bringup_security_test SOURCES dds/bringup_security_test.cpp LIBS cairn::dds cairn::synthetic cairn_test_support)
add_dependencies(dds_bringup_security_test cairn)

# The pages of cairn::report: the camera image and page text, and both pages in headless Chromium.
cairn_add_test(report_camera_image_test SOURCES report/camera_image_test.cpp LIBS cairn::report cairn::synthetic)
target_include_directories(report_camera_image_test PRIVATE ${PROJECT_SOURCE_DIR}/report/src)
cairn_add_test(report_pages_test SOURCES report/report_pages_test.cpp LIBS cairn_test_support nlohmann_json::nlohmann_json
  LABELS process)
target_compile_definitions(report_pages_test PRIVATE CAIRN_ARTEFACT_DIR="${PROJECT_BINARY_DIR}/test-artefacts")
add_dependencies(report_pages_test cairn)
cairn_add_test(dds_markers_test SOURCES dds/markers_test.cpp
  LIBS cairn::components cairn::synthetic cairn_test_support LABELS network)
# core: parallelFor, fail(why, msg) and checked preconditions.
cairn_add_test(core_parallel_test SOURCES core/parallel_for_test.cpp core/validation_test.cpp LIBS cairn::core)
# Issue 22: liveliness with SIGKILLed processes and a foreign participant.
cairn_add_test(dds_liveliness_test SOURCES dds/liveliness_test.cpp LIBS cairn::dds cairn::synthetic cairn_test_support
  LABELS network)
add_dependencies(dds_liveliness_test cairn-perception cairn-reasoning cairn-planner)
# Issue 22: interop with Eclipse Cyclone DDS (built only where Cyclone DDS is installed).
add_subdirectory(interop)
# Issue 22: MCAP recordings, read back and by @mcap/core (node; tests/mcap_reader).
cairn_add_test(recording_mcap_test SOURCES recording/mcap_file_test.cpp LIBS cairn::recording cairn::checker cairn::synthetic cairn_test_support
  LABELS process)
# Issue 23: hard input limits and cross-checks in every reader, and the CLI's bad-input classes.
cairn_add_test(hardening_test SOURCES core/limits_test.cpp perception/pcd_strict_test.cpp reasoning/reader_limits_test.cpp checker/schedule_intake_test.cpp recording/recording_limits_test.cpp
  dds/message_limits_test.cpp
  LIBS cairn::recording cairn::checker cairn::synthetic cairn_test_support)
cairn_add_test(hardening_command_test SOURCES apps/hardening_command_test.cpp LIBS cairn::perception cairn::synthetic cairn_test_support
  LABELS process)
add_dependencies(hardening_command_test cairn)
# Issue 18: clearing trials on small rendered scenes.
cairn_add_test(clearing_trial_test SOURCES eval/clearing_trial_test.cpp eval/reperception_table_test.cpp LIBS cairn::eval cairn_test_support)
cairn_add_test(trial_command_test SOURCES apps/trial_command_test.cpp LIBS cairn::core cairn_test_support
  LABELS process)
add_dependencies(trial_command_test cairn)
cairn_add_test(standing_test SOURCES reasoning/standing_test.cpp LIBS cairn::reasoning cairn::synthetic cairn_test_support)
target_include_directories(standing_test PRIVATE ${PROJECT_SOURCE_DIR}/perception/src)
cairn_add_test(support_edge_model_test SOURCES reasoning/support_edge_model_test.cpp LIBS cairn::reasoning LABELS unit)
cairn_add_test(lp_guard_test SOURCES reasoning/lp_guard_test.cpp LIBS cairn::reasoning LABELS unit)
cairn_add_test(pipeline_load_test SOURCES pipeline/load_progress_test.cpp LIBS cairn::pipeline LABELS unit)
cairn_add_test(contact_update_test SOURCES reasoning/contact_update_test.cpp LIBS cairn::reasoning)
cairn_add_test(dds_standing_graph_test SOURCES dds/standing_graph_conversion_test.cpp LIBS cairn::dds)
cairn_add_test(dds_standing_config_test SOURCES dds/standing_config_test.cpp LIBS cairn::components LABELS unit)
# Issue 18: the fitter's memory and re-perception completing an object from it.
cairn_add_test(fit_memory_test SOURCES pipeline/fit_memory_test.cpp LIBS cairn::eval cairn_test_support)
cairn_add_test(reperception_silhouette_test SOURCES pipeline/reperception_silhouette_test.cpp LIBS cairn::pipeline LABELS unit)
cairn_add_test(perception_occluded_fit_test SOURCES perception/occluded_fit_test.cpp LIBS cairn::perception cairn::synthetic)
cairn_add_test(standing_cost_test SOURCES reasoning/standing_cost_test.cpp LIBS cairn::reasoning cairn_test_support LABELS unit)
target_include_directories(standing_cost_test PRIVATE ${PROJECT_SOURCE_DIR}/reasoning/src)
cairn_add_test(counterweight_test SOURCES reasoning/counterweight_test.cpp LIBS cairn::reasoning cairn::perception cairn::synthetic cairn_test_support)
cairn_add_test(solid_bodies_test SOURCES reasoning/solid_bodies_test.cpp LIBS cairn::reasoning cairn::synthetic cairn_test_support LABELS unit)
