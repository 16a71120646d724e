#pragma once
// The scene report's style sheet, body and drawing script (the page of scene_report.h). The
// script reads `CAIRN_REPORT`, the data scene_report.cpp embeds, and THREE (three.js).

namespace cairn::report {

extern const char* const kSceneReportStyle;
extern const char* const kSceneReportBody;
/// The drawing script, including kViewScript.
extern const char* const kSceneReportScript;

}  // namespace cairn::report
