#include "server/http/state_cache.hpp"

#include "server/codec/api_codec.hpp"
#include "server/http/api_context.hpp"

namespace hstsim::http {

std::string StateCache::serialize(const runtime::Snapshot& snap, const LineSpec* line) {
  return json_response(200, codec::state_to_json(snap, line)).body;
}

std::shared_ptr<const StateCache::Text> StateCache::text(const std::shared_ptr<const runtime::Snapshot>& snap) const {
  // A load first: a store by every request would move the flag's cache line between the I/O
  // thread and the publishing worker for nothing.
  if (!asked_.load(std::memory_order_relaxed)) asked_.store(true, std::memory_order_relaxed);
  return made(snap);
}

void StateCache::published(const std::shared_ptr<const runtime::Snapshot>& snap) const {
  if (asked_.exchange(false, std::memory_order_relaxed)) made(snap);
}

std::shared_ptr<const StateCache::Text> StateCache::made(const std::shared_ptr<const runtime::Snapshot>& snap) const {
  return memo_.get(snap, [this](const runtime::Snapshot& s) {
    ++made_;
    const std::optional<LineSpec>* line = s.session ? &s.session->scenario.line : nullptr;
    return Text{serialize(s, line && *line ? &**line : nullptr)};
  });
}

std::shared_ptr<const std::string> StateCache::body(const std::shared_ptr<const runtime::Snapshot>& snap) const {
  std::shared_ptr<const Text> t = text(snap);
  return {t, &t->body};
}

HttpResponse StateCache::answer(const std::shared_ptr<const runtime::Snapshot>& snap) const {
  std::shared_ptr<const Text> t = text(snap);
  HttpResponse r;
  r.shared_body = {t, &t->body};
  r.framed = t->framed;
  return r;
}

}  // namespace hstsim::http
