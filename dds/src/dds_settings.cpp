#include "cairn/dds/dds_settings.h"

#include <filesystem>
#include <fstream>
#include <limits>
#include <type_traits>

#include "cairn/core/error.h"
#include "cairn/core/json_read.h"

namespace cairn::dds {
namespace {

std::string resolve(const std::string& path, const std::string& base_dir) {
  if (path.empty() || base_dir.empty() || std::filesystem::path(path).is_absolute()) return path;
  return (std::filesystem::path(base_dir) / path).lexically_normal().string();
}


bool readable(const std::string& path) { return std::ifstream(path).good(); }

// A dotted-quad IPv4 address ("10.0.0.2").
bool isIPv4Address(const std::string& a) {
  int parts = 0;
  std::size_t i = 0;
  while (i <= a.size()) {
    std::size_t j = i;
    while (j < a.size() && a[j] >= '0' && a[j] <= '9') ++j;
    if (j == i || j - i > 3 || std::stoi(a.substr(i, j - i)) > 255) return false;
    ++parts;
    if (j == a.size()) break;
    if (a[j] != '.') return false;
    i = j + 1;
  }
  return parts == 4;
}

}  // namespace

bool SecuritySettings::isValid(std::string* why) const {
  if (!enabled) return true;
  const std::pair<const char*, const std::string*> files[] = {
      {"identity_ca", &identity_ca},       {"identity_certificate", &identity_certificate},
      {"private_key", &private_key},       {"permissions_ca", &permissions_ca},
      {"governance", &governance},         {"permissions", &permissions}};
  for (const auto& [name, path] : files) {
    if (path->empty() || !readable(*path)) {
      if (why) {
        *why = std::string("dds.security.") + name + ": " +
               (path->empty() ? "not set" : "'" + *path + "' cannot be read");
      }
      return false;
    }
  }
  return true;
}

bool DdsSettings::isValid(std::string* why) const {
  if (domain_id < 0 || domain_id > 232) {
    if (why) *why = "dds.domain_id: " + std::to_string(domain_id) + " is not in [0, 232]";
    return false;
  }
  if (topic_prefix.empty() || topic_prefix.front() == '/' || topic_prefix.back() == '/') {
    if (why) *why = "dds.topic_prefix: '" + topic_prefix + "' must be non-empty, without / at "
                    "either end";
    return false;
  }
  if (participant_profile.empty()) {
    if (why) *why = "dds.participant_profile: empty";
    return false;
  }
  for (const std::string& peer : initial_peers) {
    if (!isIPv4Address(peer)) {
      if (why) *why = "dds.initial_peers: '" + peer + "' is not an IPv4 address";
      return false;
    }
  }
  return security.isValid(why) && limits.isValid(why);
}

std::string DdsSettings::topic(const std::string& name) const {
  return "rt/" + topic_prefix + "/" + name;
}

DdsSettings ddsSettingsFromJson(const nlohmann::json& j, const std::string& base_dir) {
  DdsSettings s;
  throwInputErrorUnless(j.is_object(), "dds: not an object");
  readJsonField(j, "domain_id", "dds", &s.domain_id);
  readJsonField(j, "topic_prefix", "dds", &s.topic_prefix);
  readJsonField(j, "qos_profiles", "dds", &s.qos_profiles);
  s.qos_profiles = resolve(s.qos_profiles, base_dir);
  readJsonField(j, "participant_profile", "dds", &s.participant_profile);
  readJsonField(j, "initial_peers", "dds", &s.initial_peers);
  if (j.contains("security")) {
    const nlohmann::json& sj = j.at("security");
    throwInputErrorUnless(sj.is_object(), "dds.security: not an object");
    SecuritySettings& sec = s.security;
    readJsonField(sj, "enabled", "dds.security", &sec.enabled);
    for (auto [key, field] : {std::pair<const char*, std::string*>{"identity_ca", &sec.identity_ca},
                              {"identity_certificate", &sec.identity_certificate},
                              {"private_key", &sec.private_key},
                              {"permissions_ca", &sec.permissions_ca},
                              {"governance", &sec.governance},
                              {"permissions", &sec.permissions}}) {
      readJsonField(sj, key, "dds.security", field);
      *field = resolve(*field, base_dir);
    }
  }
  if (j.contains("limits")) {
    const nlohmann::json& lj = j.at("limits");
    throwInputErrorUnless(lj.is_object(), "dds.limits: not an object");
    MessageLimits& l = s.limits;
    readJsonField(lj, "max_points", "dds.limits", &l.max_points);
    readJsonField(lj, "max_cloud_bytes", "dds.limits", &l.max_cloud_bytes);
    readJsonField(lj, "max_point_fields", "dds.limits", &l.max_point_fields);
    readJsonField(lj, "max_objects", "dds.limits", &l.max_objects);
    readJsonField(lj, "max_edges", "dds.limits", &l.max_edges);
    readJsonField(lj, "max_hull_points", "dds.limits", &l.max_hull_points);
    readJsonField(lj, "max_steps", "dds.limits", &l.max_steps);
    readJsonField(lj, "max_braces", "dds.limits", &l.max_braces);
    readJsonField(lj, "max_samples", "dds.limits", &l.max_samples);
    readJsonField(lj, "max_string", "dds.limits", &l.max_string);
  }
  std::string why;
  if (!s.isValid(&why)) throw InputError(why);
  return s;
}

nlohmann::json toJson(const DdsSettings& s) {
  const MessageLimits& l = s.limits;
  return {{"domain_id", s.domain_id},
          {"topic_prefix", s.topic_prefix},
          {"qos_profiles", s.qos_profiles},
          {"participant_profile", s.participant_profile},
          {"initial_peers", s.initial_peers},
          {"security",
           {{"enabled", s.security.enabled},
            {"identity_ca", s.security.identity_ca},
            {"identity_certificate", s.security.identity_certificate},
            {"private_key", s.security.private_key},
            {"permissions_ca", s.security.permissions_ca},
            {"governance", s.security.governance},
            {"permissions", s.security.permissions}}},
          {"limits",
           {{"max_points", l.max_points},
            {"max_cloud_bytes", l.max_cloud_bytes},
            {"max_point_fields", l.max_point_fields},
            {"max_objects", l.max_objects},
            {"max_edges", l.max_edges},
            {"max_hull_points", l.max_hull_points},
            {"max_steps", l.max_steps},
            {"max_braces", l.max_braces},
            {"max_samples", l.max_samples},
            {"max_string", l.max_string}}}};
}

}  // namespace cairn::dds
