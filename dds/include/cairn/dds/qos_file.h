#pragma once
/// @file
/// Where a component finds its default QoS profiles (config/cairn_qos.xml) at run time, when its
/// settings name no file (DdsSettings::qos_profiles empty).

#include <string>

namespace cairn::dds {

/// The default QoS profiles file, in this order: the environment variable CAIRN_QOS_FILE when it
/// is set and not empty (returned as given, even when the file is missing, so that loading it
/// names the problem); else the installed copy next to the running program,
/// <program dir>/../share/cairn/cairn_qos.xml, when it exists; else "" (the copy built into
/// cairn, builtinQosProfiles()). Does not throw.
std::string defaultQosProfilesFile();

}  // namespace cairn::dds
