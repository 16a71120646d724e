#pragma once
/// @file
/// three.js, the 3D library the scene report inlines (Debian's libjs-three).

#include <string>

namespace cairn::report {

/// Where Debian's libjs-three installs the minified build.
inline constexpr const char* kDefaultThreeJsPath = "/usr/share/javascript/three/three.min.js";

/// The text of three.min.js at `path`.
/// @throws InputError naming the path and the package to install when the file is missing,
///         unreadable or does not look like three.js.
std::string readThreeJs(const std::string& path = kDefaultThreeJsPath);

}  // namespace cairn::report
