#include "server/http/state_cache.hpp"

#include "server/codec/api_codec.hpp"
#include "server/http/api_context.hpp"

namespace hstsim::http {

std::string StateCache::serialize(const runtime::Snapshot& snap) {
  return json_response(200, codec::state_to_json(snap)).body;
}

std::shared_ptr<const std::string> StateCache::body(const std::shared_ptr<const runtime::Snapshot>& snap) const {
  {
    std::lock_guard lk(mu_);
    if (snap_ == snap) return body_;
  }
  // Serialized outside the lock: readers of the current body never wait on it. Two threads
  // missing at once both serialize; the newer snapshot is kept.
  auto fresh = std::make_shared<const std::string>(serialize(*snap));
  std::lock_guard lk(mu_);
  if (!snap_ || snap->version >= snap_->version) {
    snap_ = snap;
    body_ = fresh;
  }
  return fresh;
}

}  // namespace hstsim::http
