#include "cairn/report/three_js.h"

#include <fstream>
#include <sstream>

#include "cairn/core/error.h"

namespace cairn::report {

std::string readThreeJs(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  throwInputErrorUnless(static_cast<bool>(in),
                        path + ": three.js not found (install Debian's libjs-three: "
                               "apt-get install libjs-three, or run scripts/setup.sh)");
  std::stringstream text;
  text << in.rdbuf();
  std::string js = text.str();
  throwInputErrorUnless(js.find("WebGLRenderer") != std::string::npos,
                        path + ": not three.js (no WebGLRenderer in it)");
  // Inlined in a <script> element: a "</script" inside would end it early.
  for (std::size_t at = js.find("</script"); at != std::string::npos;
       at = js.find("</script", at)) {
    js.replace(at, 2, "<\\/");
  }
  return js;
}

}  // namespace cairn::report
