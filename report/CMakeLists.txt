# cairn::report: the pages a person looks at: the scene report (camera view, 3D view, support
# graph, plan steps; three.js from Debian's libjs-three inlined at run time) and the evaluation
# page. Pure page builders: they take the pipeline's results and return HTML text.
add_library(cairn_report
  src/html.cpp
  src/primitive_json.cpp
  src/camera_image.cpp
  src/three_js.cpp
  src/view_script.cpp
  src/scene_report_script.cpp
  src/scene_report.cpp
  src/eval_page_script.cpp
  src/eval_page.cpp
)
add_library(cairn::report ALIAS cairn_report)
set_target_properties(cairn_report PROPERTIES EXPORT_NAME report OUTPUT_NAME cairn_report)
target_include_directories(cairn_report PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>)
target_link_libraries(cairn_report PUBLIC cairn::core cairn::perception cairn::reasoning cairn::planner)
install(TARGETS cairn_report EXPORT cairnTargets)
