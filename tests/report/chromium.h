#pragma once
// Headless Chromium (Debian's `chromium`) for the page tests: opens a local HTML file, returns
// the DOM after the scripts ran and the console messages, or writes a screenshot. Runs with a
// fresh profile and no network services, so it works as root and offline.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <regex>
#include <string>

#include "apps/cli_fixture.h"

namespace cairn::testing {

/// The chromium binary, or "" when it is not installed.
inline std::string chromiumBinary() {
  for (const char* path : {"/usr/bin/chromium", "/usr/bin/chromium-browser"}) {
    if (::access(path, X_OK) == 0) return path;
  }
  return {};
}

struct BrowserRun {
  int exit_code = -1;
  std::string dom;      ///< --dump-dom output
  /// The page's console messages (logged or thrown; Chromium logs every level as INFO:CONSOLE),
  /// without SwiftShader's "GL Driver Message" performance notes, which are not the page's.
  std::string console;
};

/// Runs chromium on `page` with `mode` ("--dump-dom", optionally with
/// "--screenshot=PATH --window-size=W,H" in the same run); `scratch` holds the profile and the
/// captured output.
inline BrowserRun runChromium(const std::filesystem::path& page, const std::string& mode,
                              const std::filesystem::path& scratch) {
  const std::filesystem::path profile = scratch / "chromium-profile";
  std::filesystem::remove_all(profile);
  std::filesystem::create_directories(profile);
  const std::string out = (scratch / "chromium.out").string();
  const std::string log = (scratch / "chromium.log").string();
  // SwiftShader gives headless Chromium a software WebGL, so the 3D view is drawn as well.
  const std::string command =
      "'" + chromiumBinary() + "' --headless --no-sandbox --disable-gpu --disable-quic " +
      "--no-first-run --disable-background-networking --disable-component-update " +
      "--disable-sync --use-angle=swiftshader --enable-unsafe-swiftshader " +
      "--enable-logging=stderr --v=0 " +
      "--user-data-dir='" + profile.string() + "' " + mode + " 'file://" + page.string() +
      "' > '" + out + "' 2> '" + log + "'";
  BrowserRun run;
  const int status = std::system(command.c_str());
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.dom = readFile(out);
  std::istringstream lines(readFile(log));
  for (std::string line; std::getline(lines, line);) {
    if (line.find(":CONSOLE") != std::string::npos &&
        line.find("GL Driver Message") == std::string::npos) {
      run.console += line + "\n";
    }
  }
  std::filesystem::remove_all(profile);
  return run;
}

/// The attributes of the element with id `id` in `dom` (name -> value; HTML entities left as
/// they are), empty when there is no such element.
inline std::map<std::string, std::string> elementAttributes(const std::string& dom,
                                                            const std::string& id) {
  std::map<std::string, std::string> attributes;
  const std::regex element("<[a-z]+[^>]*\\bid=\"" + id + "\"[^>]*>");
  std::smatch m;
  if (!std::regex_search(dom, m, element)) return attributes;
  const std::string tag = m.str();
  const std::regex attribute("([a-z-]+)=\"([^\"]*)\"");
  for (auto it = std::sregex_iterator(tag.begin(), tag.end(), attribute);
       it != std::sregex_iterator(); ++it) {
    attributes[(*it)[1]] = (*it)[2];
  }
  return attributes;
}

}  // namespace cairn::testing
