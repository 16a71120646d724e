#pragma once
/// @file
/// How a component joins the DDS domain: domain id, topic prefix, QoS profiles, security and the
/// limits on incoming samples. Read from the "dds" object of a component config file (JSON):
/// ```
/// "dds": {"domain_id": 0, "topic_prefix": "cairn", "qos_profiles": "config/cairn_qos.xml",
///         "participant_profile": "cairn_loopback", "liveliness_timeout_s": 2,
///         "initial_peers": ["10.0.0.2"],
///         "security": {"enabled": false, ...}, "limits": {"max_objects": 512, ...}}
/// ```
/// Every field is optional; defaults below.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cairn/dds/message_limits.h"

namespace cairn::dds {

/// DDS Security (Fast DDS builtin plugins): PKI-DH authentication, Access-Permissions access
/// control, AES-GCM-GMAC cryptography. Paths are files (PEM certificates / key, S/MIME-signed
/// governance and permissions documents); scripts/make_test_pki.sh makes a test set.
struct SecuritySettings {
  bool enabled = false;
  std::string identity_ca;           ///< CA certificate that signed every identity (PEM)
  std::string identity_certificate;  ///< this participant's certificate (PEM)
  std::string private_key;           ///< its private key (PEM)
  std::string permissions_ca;        ///< CA that signed governance and permissions (PEM)
  std::string governance;            ///< signed governance document (.smime)
  std::string permissions;           ///< this participant's signed permissions (.smime)

  /// True when disabled, or when every path is set and names a readable file; otherwise false
  /// with the reason in `*why` (if not null).
  bool isValid(std::string* why) const;
};

/// The DDS side of a component.
struct DdsSettings {
  int domain_id = 0;                    ///< DDS domain, [0, 232]
  std::string topic_prefix = "cairn";   ///< topics are rt/<prefix>/<name>
  /// Fast DDS XML profiles file; empty: $CAIRN_QOS_FILE, else the installed
  /// share/cairn/cairn_qos.xml, else the copy built into cairn (see cairn/dds/qos_file.h).
  std::string qos_profiles;
  /// Participant profile of that file ("cairn", "cairn_lan_udp", "cairn_loopback", "cairn_udp").
  std::string participant_profile = "cairn";
  /// IPv4 addresses of other hosts to announce this participant to (unicast discovery), added to
  /// the profile's initial peers; for networks without multicast (e.g. between network
  /// namespaces, or across routers). Each address is tried on the domain's discovery ports of the
  /// first participant ids (the profile's maxInitialPeersRange, 4 by default, 32 in cairn's).
  std::vector<std::string> initial_peers;
  SecuritySettings security;
  MessageLimits limits;

  /// True when usable; otherwise false with the reason in `*why` (if not null).
  bool isValid(std::string* why) const;

  /// The DDS topic name for `name`: "rt/<prefix>/<name>" (ROS 2 topic /<prefix>/<name>).
  std::string topic(const std::string& name) const;
};

/// Reads DdsSettings from the "dds" object (missing fields keep their defaults). Relative paths
/// are resolved against `base_dir` (the config file's directory) when it is not empty.
/// @throws InputError naming the field when a field has the wrong type or the settings are not
///         valid.
DdsSettings ddsSettingsFromJson(const nlohmann::json& j, const std::string& base_dir = {});

/// The JSON form (paths as stored).
nlohmann::json toJson(const DdsSettings& settings);

/// The topic names, relative to the prefix.
inline constexpr const char* kGraphTopic = "support_graph";
inline constexpr const char* kPlanTopic = "removal_plan";
inline constexpr const char* kScheduleTopic = "grasp_schedule";
inline constexpr const char* kRequestTopic = "task_request";
inline constexpr const char* kCloudTopic = "cloud";
inline constexpr const char* kSceneMarkersTopic = "markers/scene";  ///< perception's MarkerArray
inline constexpr const char* kPlanMarkersTopic = "markers/plan";    ///< reasoning's MarkerArray

/// Profile names of config/cairn_qos.xml.
inline constexpr const char* kResultWriterProfile = "cairn_result_writer";
inline constexpr const char* kResultReaderProfile = "cairn_result_reader";
inline constexpr const char* kRequestWriterProfile = "cairn_request_writer";
inline constexpr const char* kRequestReaderProfile = "cairn_request_reader";
inline constexpr const char* kCloudWriterProfile = "cairn_cloud_writer";
inline constexpr const char* kCloudReaderProfile = "cairn_cloud_reader";
inline constexpr const char* kMarkerWriterProfile = "cairn_marker_writer";

}  // namespace cairn::dds
