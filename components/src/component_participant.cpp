#include "component_participant.h"

#include "cairn/core/error.h"

namespace cairn::dds::detail {
namespace {

bool sameSecurity(const SecuritySettings& a, const SecuritySettings& b) {
  if (a.enabled != b.enabled) return false;
  if (!a.enabled) return true;
  return a.identity_ca == b.identity_ca && a.identity_certificate == b.identity_certificate &&
         a.private_key == b.private_key && a.permissions_ca == b.permissions_ca &&
         a.governance == b.governance && a.permissions == b.permissions;
}

}  // namespace

Participant& componentParticipant(const DdsSettings& settings, const std::string& name,
                                  Participant* shared, std::unique_ptr<Participant>* own) {
  if (!shared) {
    *own = std::make_unique<Participant>(settings, name);
    return **own;
  }
  const DdsSettings& s = shared->settings();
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

}  // namespace cairn::dds::detail
