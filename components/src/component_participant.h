#pragma once
// The participant a component runs on: the caller's, shared by the components of one process
// (cairn bringup), or one of its own. Private to dds/src.

#include <memory>
#include <string>

#include "cairn/dds/dds_settings.h"
#include "cairn/dds/participant.h"

namespace cairn::components::detail {

/// `*shared` when not null, after checking that it was made from the participant part of
/// `settings` (domain, QoS profiles, participant profile, initial peers, security); otherwise a
/// new participant named `name`, owned by `*own`.
/// @throws InputError when the shared participant's settings differ (naming the field);
///         DdsError when Fast DDS refuses a new participant.
dds::Participant& componentParticipant(const dds::DdsSettings& settings, const std::string& name,
                                       dds::Participant* shared,
                                       std::unique_ptr<dds::Participant>* own);

}  // namespace cairn::components::detail
