#pragma once
// The worker thread of a component and its lifecycle, the same in cairn-perception,
// cairn-reasoning and cairn-planner: the mutex that guards the component's state, the condition
// variable its listener callbacks wake the worker with, a start that runs the worker loop once,
// and a stop that happens once (the stopping flag, wake, join, then the component's teardown and
// its final "stopped" line). Private to dds/src.
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>

namespace cairn::components::detail {

class ComponentWorker {
 public:
  ComponentWorker() = default;
  /// Joins a worker that was started and never stopped (stop() should have been called).
  ~ComponentWorker();
  ComponentWorker(const ComponentWorker&) = delete;
  ComponentWorker& operator=(const ComponentWorker&) = delete;

  /// Guards the component's state (and stopping()).
  std::mutex& mutex() const { return mutex_; }
  /// Wakes the worker: notify after changing what its loop waits for.
  std::condition_variable& cv() { return cv_; }
  /// True once stop() has begun; read with mutex() held. The worker loop ends when it is.
  bool stopping() const { return stopping_; }

  /// Runs `loop` on the worker thread. Does nothing when it already runs or stop() has begun.
  void start(std::function<void()> loop);

  /// Stops, once: sets stopping(), wakes and joins the worker, calls `after_join` (the
  /// component's teardown, e.g. resetting its readers so no callback runs into a half-destroyed
  /// component), then `stopped` with mutex() held (the final log line). Later calls do nothing.
  void stop(const std::function<void()>& after_join, const std::function<void()>& stopped);

 private:
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  bool stopping_ = false;
  bool stopped_ = false;
  std::thread thread_;
};

}  // namespace cairn::components::detail
