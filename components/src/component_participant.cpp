#include "component_participant.h"

#include "cairn/core/error.h"

namespace cairn::components::detail {
namespace {

bool sameSecurity(const dds::SecuritySettings& a, const dds::SecuritySettings& b) {
  if (a.enabled != b.enabled) return false;
  if (!a.enabled) return true;
  return a.identity_ca == b.identity_ca && a.identity_certificate == b.identity_certificate &&
         a.private_key == b.private_key && a.permissions_ca == b.permissions_ca &&
         a.governance == b.governance && a.permissions == b.permissions;
}

}  // namespace

dds::Participant& componentParticipant(const dds::DdsSettings& settings, const std::string& name,
                                       dds::Participant* shared,
                                       std::unique_ptr<dds::Participant>* own) {
  if (!shared) {
    *own = std::make_unique<dds::Participant>(settings, name);
    return **own;
  }
  const dds::DdsSettings& s = shared->settings();
  const char* differs = nullptr;
  if (s.domain_id != settings.domain_id) {
    differs = "domain_id";
  } else if (s.qos_profiles != settings.qos_profiles) {
    differs = "qos_profiles";
  } else if (s.participant_profile != settings.participant_profile) {
    differs = "participant_profile";
  } else if (s.initial_peers != settings.initial_peers) {
    differs = "initial_peers";
  } else if (!sameSecurity(s.security, settings.security)) {
    differs = "security";
  }
  if (differs) {
    throw InputError(name + ": the shared participant '" + shared->name() +
                     "' was made with another dds." + differs + " than this component's");
  }
  return *shared;
}

}  // namespace cairn::components::detail
