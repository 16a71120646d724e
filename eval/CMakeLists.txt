# Evaluation against the true world. The clearing trials sit on synthetic (renderer + Bullet),
# the pipeline (perception, reasoning, planner) and nothing above.
add_library(cairn_eval
  src/trial_scene.cpp
  src/trial_policy.cpp
  src/step_execution.cpp
  src/clearing_trial.cpp
  src/trial_report.cpp
)
add_library(cairn::eval ALIAS cairn_eval)
set_target_properties(cairn_eval PROPERTIES EXPORT_NAME eval OUTPUT_NAME cairn_eval)
target_include_directories(cairn_eval PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(cairn_eval PUBLIC cairn::core cairn::perception cairn::reasoning
  cairn::synthetic cairn::pipeline)
install(TARGETS cairn_eval EXPORT cairnTargets)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
