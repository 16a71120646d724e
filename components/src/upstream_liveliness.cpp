#include "upstream_liveliness.h"

namespace cairn::components::detail {

bool UpstreamLiveliness::update(int alive, int not_alive) {
  const nlohmann::json fields = {
      {"topic", topic_}, {"alive_writers", alive}, {"not_alive_writers", not_alive}};
  const bool lost = not_alive > not_alive_;
  if (lost) {
    log_->warn("upstream_lost", fields);
  } else if (alive < alive_) {
    log_->info("upstream_left", fields);
  } else if (alive > alive_) {
    log_->info("upstream_alive", fields);
  }
  alive_ = alive;
  not_alive_ = not_alive;
  return lost;
}

}  // namespace cairn::components::detail
