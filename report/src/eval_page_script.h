#pragma once
// The evaluation page's style sheet, body and drawing script (eval_page.h). The script reads
// `CAIRN_EVAL`, the data eval_page.cpp embeds.

namespace cairn::report {

extern const char* const kEvalPageStyle;
extern const char* const kEvalPageBody;
/// The drawing script, including kViewScript.
extern const char* const kEvalPageScript;

}  // namespace cairn::report
