// cairn: offline tool for the perception -> support reasoning -> planning pipeline.
#include <exception>
#include <new>
#include <iostream>

#include "cairn/core/error.h"
#include "cairn/core/process_memory.h"
#include "command.h"

int main(int argc, char** argv) {
  cairn::keepFreedMemory();
  CLI::App app{
      "cairn: probabilistic object primitives and support relations for clearing a table.\n"
      "Exit codes: 0 ok, 1 a check failed, 2 unusable input."};
  app.require_subcommand(1);
  cairn::cli::Runner runner;
  cairn::cli::addFitCommand(app, runner);
  cairn::cli::addEvalSegCommand(app, runner);
  cairn::cli::addSynthCommand(app, runner);
  cairn::cli::addEvalCommand(app, runner);
  cairn::cli::addAnalyzeCommand(app, runner);
  cairn::cli::addScheduleCommand(app, runner);
  cairn::cli::addPlanCommand(app, runner);
  cairn::cli::addBringupCommand(app, runner);
  cairn::cli::addRecordCommand(app, runner);
  cairn::cli::addReplayCommand(app, runner);
  cairn::cli::addCheckPlanCommand(app, runner);
  cairn::cli::addReportCommand(app, runner);
  cairn::cli::addTrialCommand(app, runner);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    return runner ? runner() : 2;
  } catch (const cairn::InputError& e) {
    std::cerr << "cairn: error: " << e.what() << "\n";
    return 2;
  } catch (const std::bad_alloc&) {
    // Every reader and option checks its sizes against cairn/core/limits.h before allocating,
    // so this is an input within those limits that still does not fit this machine's memory.
    std::cerr << "cairn: error: out of memory: the input or the options ask for more memory "
                 "than this machine has (try fewer samples, points or objects)\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "cairn: internal error: " << e.what() << "\n";
    return 1;
  }
}
