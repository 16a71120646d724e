#include "cairn/components/shutdown.h"

#include <algorithm>
#include <atomic>
#include <csignal>
#include <thread>

namespace cairn::components {
namespace {

std::atomic<int> g_signal{0};
std::atomic<bool> g_requested{false};

extern "C" void onShutdownSignal(int signal) {
  g_signal.store(signal);
  g_requested.store(true);
}

}  // namespace

void installShutdownHandlers() {
  struct sigaction action {};
  action.sa_handler = onShutdownSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

bool shutdownRequested() { return g_requested.load(); }

void requestShutdown() { g_requested.store(true); }

int shutdownSignal() { return g_signal.load(); }

bool waitForShutdown(std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (!g_requested.load()) {
    const auto now = std::chrono::steady_clock::now();
    if (now >= end) break;
    std::this_thread::sleep_for(std::min<std::chrono::steady_clock::duration>(
        end - now, std::chrono::milliseconds(20)));
  }
  return g_requested.load();
}

}  // namespace cairn::components
