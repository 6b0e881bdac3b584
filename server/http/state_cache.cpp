#include "server/http/state_cache.hpp"

#include "server/codec/api_codec.hpp"
#include "server/http/api_context.hpp"

namespace hstsim::http {

std::string StateCache::serialize(const runtime::Snapshot& snap) {
  return json_response(200, codec::state_to_json(snap)).body;
}

std::shared_ptr<const std::string> StateCache::body(const std::shared_ptr<const runtime::Snapshot>& snap) const {
  return memo_.get(snap, &StateCache::serialize);
}

}  // namespace hstsim::http
