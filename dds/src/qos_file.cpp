#include "cairn/dds/qos_file.h"

#include <cstdlib>
#include <filesystem>
#include <system_error>

namespace cairn::dds {

std::string defaultQosProfilesFile() {
  if (const char* env = std::getenv("CAIRN_QOS_FILE"); env && *env) return env;
  std::error_code ec;
  const std::filesystem::path program = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return {};
  const std::filesystem::path installed =
      program.parent_path().parent_path() / "share" / "cairn" / "cairn_qos.xml";
  return std::filesystem::is_regular_file(installed, ec) ? installed.string() : std::string();
}

}  // namespace cairn::dds
