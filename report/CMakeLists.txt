# cairn::report: the pages a person looks at: the scene report (camera view, 3D view, support
# graph, plan steps; three.js from Debian's libjs-three inlined at run time) and the evaluation
# page. Pure page builders: they take the pipeline's results and return HTML text.
cairn_add_library(report
  SOURCES
    src/html.cpp
    src/primitive_json.cpp
    src/camera_image.cpp
    src/three_js.cpp
    src/view_script.cpp
    src/scene_report_script.cpp
    src/scene_report.cpp
    src/eval_page_script.cpp
    src/eval_page.cpp
  PUBLIC cairn::core cairn::perception cairn::reasoning cairn::eval cairn::planner)
