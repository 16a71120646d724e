#include "component_worker.h"

namespace cairn::components::detail {

ComponentWorker::~ComponentWorker() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void ComponentWorker::start(std::function<void()> loop) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (thread_.joinable() || stopping_) return;
  thread_ = std::thread(std::move(loop));
}

void ComponentWorker::stop(const std::function<void()>& after_join,
                           const std::function<void()>& stopped) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (stopped_) return;
    stopping_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  if (after_join) after_join();
  std::lock_guard<std::mutex> lock(mutex_);
  stopped_ = true;
  if (stopped) stopped();
}

}  // namespace cairn::components::detail
