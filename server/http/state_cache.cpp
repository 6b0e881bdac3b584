#include "server/http/state_cache.hpp"

#include "server/codec/api_codec.hpp"
#include "server/http/api_context.hpp"

namespace hstsim::http {

std::string StateCache::serialize(const runtime::Snapshot& snap, const LineSpec* line) {
  return json_response(200, codec::state_to_json(snap, line)).body;
}

std::shared_ptr<const StateCache::Text> StateCache::text(const std::shared_ptr<const runtime::Snapshot>& snap) const {
  return memo_.get(snap, [](const runtime::Snapshot& s) {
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
