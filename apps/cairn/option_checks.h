#pragma once
// Checks of command-line values shared by the cairn subcommands (docs/cli-errors.md lists the
// messages). Each throws cairn::InputError (exit 2) naming the option and the accepted range.

#include <CLI/CLI.hpp>
#include <string>

namespace cairn::cli {

/// A CLI11 check for unsigned options (--seed): refuses "-1", which CLI11 would wrap to 2^64-1.
const CLI::Validator& unsignedInteger();

/// --target: -1 (the default: clear the table) or an object id >= 2.
void requireTarget(int target);

/// -m / --samples: 1 .. limits::kMaxSamples.
void requireSamples(long long samples, const std::string& option = "-m");

/// The extension of `path` in lower case (".PCD" -> ".pcd"), so every command accepts the same
/// spellings.
std::string lowerExtension(const std::string& path);

}  // namespace cairn::cli
