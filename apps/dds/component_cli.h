#pragma once
// Command-line options shared by cairn-perception, cairn-reasoning and `cairn bringup`: the config
// file and overrides of its DDS settings.

#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cairn/components/component_config.h"

namespace cairn::apps {

/// Overrides of the config file's "dds" object.
struct DdsOverrides {
  std::optional<int> domain_id;
  std::optional<std::string> topic_prefix;
  std::optional<std::string> participant_profile;
  std::optional<std::string> qos_profiles;
  std::vector<std::string> initial_peers;  ///< added to the config's dds.initial_peers
};

/// Adds --domain, --prefix, --profile, --qos, --peer.
void addDdsOptions(CLI::App& app, DdsOverrides* overrides);

/// Reads `config_path` (or the defaults when empty) and applies `overrides` to its DDS settings
/// (and to those of both components). @throws InputError.
components::ComponentConfig loadConfig(const std::string& config_path,
                                       const DdsOverrides& overrides);

/// Runs a component process's main loop: installs the SIGINT/SIGTERM handlers, calls `start`,
/// waits for a signal (or for `done()` when given and true), calls `stop`. Returns 0.
int runUntilShutdown(const std::function<void()>& start, const std::function<void()>& stop,
                     const std::function<bool()>& done = {});

}  // namespace cairn::apps
