#include "component_cli.h"

#include <chrono>

#include "cairn/components/shutdown.h"
#include "cairn/core/error.h"

namespace cairn::apps {

void addDdsOptions(CLI::App& app, DdsOverrides* o) {
  app.add_option("--domain", o->domain_id, "DDS domain id (overrides the config)");
  app.add_option("--prefix", o->topic_prefix, "topic prefix: topics are rt/PREFIX/... (default cairn)");
  app.add_option("--profile", o->participant_profile,
                 "participant profile: cairn (LAN, multicast), cairn_lan_udp (LAN, no shared "
                 "memory), cairn_loopback, cairn_udp");
  app.add_option("--qos", o->qos_profiles, "Fast DDS XML profiles file (default: built in)");
  app.add_option("--peer", o->initial_peers,
                 "IPv4 address of another host to discover over unicast (repeatable; adds to the "
                 "config's dds.initial_peers)");
}

components::ComponentConfig loadConfig(const std::string& config_path, const DdsOverrides& o) {
  components::ComponentConfig c =
      config_path.empty() ? components::componentConfigFromJson(nlohmann::json::object())
                          : components::readComponentConfig(config_path);
  if (o.domain_id) c.dds.domain_id = *o.domain_id;
  if (o.topic_prefix) c.dds.topic_prefix = *o.topic_prefix;
  if (o.participant_profile) c.dds.participant_profile = *o.participant_profile;
  if (o.qos_profiles) c.dds.qos_profiles = *o.qos_profiles;
  c.dds.initial_peers.insert(c.dds.initial_peers.end(), o.initial_peers.begin(),
                             o.initial_peers.end());
  std::string why;
  if (!c.dds.isValid(&why)) throw InputError(why);
  c.perception.dds = c.dds;
  c.reasoning.dds = c.dds;
  c.planner.dds = c.dds;
  return c;
}

int runUntilShutdown(const std::function<void()>& start, const std::function<void()>& stop,
                     const std::function<bool()>& done) {
  components::installShutdownHandlers();
  start();
  while (!components::waitForShutdown(std::chrono::milliseconds(100))) {
    if (done && done()) break;
  }
  stop();
  return 0;
}

}  // namespace cairn::apps
