#include "ros2msg_schemas.h"

#include <map>
#include <set>
#include <sstream>
#include <vector>

namespace cairn::recording::detail {

// The compiled-in .msg texts by "pkg/Name" (recording/CMakeLists.txt generates the table).
const std::map<std::string, std::string>& msgDefinitions();

namespace {

const std::set<std::string>& primitives() {
  static const std::set<std::string> p = {"bool",   "byte",   "char",   "float32", "float64",
                                          "int8",   "uint8",  "int16",  "uint16",  "int32",
                                          "uint32", "int64",  "uint64", "string",  "wstring"};
  return p;
}

// The message types a .msg text uses, as "pkg/Name", in order of first use.
std::vector<std::string> usedTypes(const std::string& package, const std::string& text) {
  std::vector<std::string> used;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    std::istringstream words(line.substr(0, line.find('#')));
    std::string type;
    if (!(words >> type)) continue;
    type = type.substr(0, type.find('['));  // arrays: T[], T[3], T[<=3]
    type = type.substr(0, type.find("<="));  // bounded strings
    if (primitives().count(type)) continue;
    used.push_back(type.find('/') == std::string::npos ? package + "/" + type : type);
  }
  return used;
}

bool appendDependencies(const std::string& type, std::set<std::string>* seen, std::string* out) {
  const auto& defs = msgDefinitions();
  const auto it = defs.find(type);
  if (it == defs.end()) return false;
  for (const std::string& dep : usedTypes(type.substr(0, type.find('/')), it->second)) {
    if (!seen->insert(dep).second) continue;
    const auto d = defs.find(dep);
    if (d == defs.end()) return false;
    *out += std::string(80, '=') + "\nMSG: " + dep + "\n" + d->second;
    if (!appendDependencies(dep, seen, out)) return false;
  }
  return true;
}

}  // namespace

std::string ros2TypeName(const std::string& dds) {
  const std::string mid = "::msg::dds_::";
  const auto at = dds.find(mid);
  if (at == std::string::npos || at == 0 || dds.size() < at + mid.size() + 2 || dds.back() != '_') {
    return "";
  }
  return dds.substr(0, at) + "/msg/" + dds.substr(at + mid.size(), dds.size() - at - mid.size() - 1);
}

std::string ddsTypeName(const std::string& ros2) {
  const auto slash = ros2.find('/');
  const auto last = ros2.rfind('/');
  if (slash == std::string::npos || slash == 0 || last + 1 >= ros2.size()) return "";
  if (last != slash && ros2.substr(slash, last - slash + 1) != "/msg/") return "";
  return ros2.substr(0, slash) + "::msg::dds_::" + ros2.substr(last + 1) + "_";
}

std::string ros2msgSchema(const std::string& ros2_type_name) {
  const auto slash = ros2_type_name.find('/');
  const std::string key =
      ros2_type_name.substr(0, slash) + "/" + ros2_type_name.substr(ros2_type_name.rfind('/') + 1);
  const auto& defs = msgDefinitions();
  const auto it = defs.find(key);
  if (it == defs.end()) return "";
  std::string out = it->second;
  std::set<std::string> seen = {key};
  if (!appendDependencies(key, &seen, &out)) return "";
  return out;
}

}  // namespace cairn::recording::detail
