#pragma once
/// @file
/// Clean shutdown on SIGINT / SIGTERM: the handler only sets a flag (async-signal-safe); a
/// process waits on it with waitForShutdown and then stops its components in order.

#include <chrono>

namespace cairn::components {

/// Installs handlers for SIGINT and SIGTERM that request shutdown. Idempotent.
void installShutdownHandlers();

/// Whether a shutdown was requested (by a signal or requestShutdown).
bool shutdownRequested();

/// Requests shutdown (as a signal would).
void requestShutdown();

/// The signal that requested shutdown (0: none or requestShutdown).
int shutdownSignal();

/// Sleeps until shutdown is requested or `timeout` has passed; returns shutdownRequested().
bool waitForShutdown(std::chrono::milliseconds timeout);

}  // namespace cairn::components
