#pragma once
// The `cairn` command-line tool: one subcommand per file. Each file defines a function
// `void addXxxCommand(CLI::App& app, Runner& runner)` that adds its subcommand and, in the
// subcommand's callback, sets `runner` to the function that does the work and returns the exit
// code: 0 ok, 1 a check failed, 2 unusable input (throw cairn::InputError for that).

#include <CLI/CLI.hpp>
#include <functional>

namespace cairn::cli {

using Runner = std::function<int()>;

void addFitCommand(CLI::App& app, Runner& runner);
void addEvalSegCommand(CLI::App& app, Runner& runner);
void addSynthCommand(CLI::App& app, Runner& runner);
void addEvalCommand(CLI::App& app, Runner& runner);
void addAnalyzeCommand(CLI::App& app, Runner& runner);
void addScheduleCommand(CLI::App& app, Runner& runner);
void addPlanCommand(CLI::App& app, Runner& runner);
void addBringupCommand(CLI::App& app, Runner& runner);
void addRecordCommand(CLI::App& app, Runner& runner);
void addReplayCommand(CLI::App& app, Runner& runner);
void addCheckPlanCommand(CLI::App& app, Runner& runner);
void addReportCommand(CLI::App& app, Runner& runner);
void addTrialCommand(CLI::App& app, Runner& runner);

}  // namespace cairn::cli
