#pragma once
// JavaScript shared by the report pages (no library needed): base64 decoding, the object
// palette, primitive wireframes in frame C and the camera view on a 2D canvas.

namespace cairn::report {

/// Defines cairnDecode, cairnFloats, cairnColour, cairnSegments and cairnCameraView (see the
/// comments in the script).
extern const char* const kViewScript;

}  // namespace cairn::report
