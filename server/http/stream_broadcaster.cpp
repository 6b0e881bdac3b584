#include "server/http/stream_broadcaster.hpp"

#include "server/codec/api_codec.hpp"
#include "server/codec/columns_frame.hpp"
#include "server/codec/foxglove_codec.hpp"

namespace hstsim::http {

StreamBroadcaster::StreamBroadcaster(runtime::SimRunner& runner) : runner_(runner), last_event_(runner.last_event_seq()) {}

namespace {

/// Whether the batch's rows are a comparison's runs, those of the snapshot's load.
bool same_runs(const runtime::StreamBatch& batch, const runtime::Snapshot& snap) {
  return snap.session && snap.session->compared() && batch.session && batch.session->epoch == snap.session->epoch;
}

}  // namespace

Broadcast StreamBroadcaster::tick(std::size_t listeners, double wall_ms) {
  Broadcast out;
  runtime::StreamBatch batch = runner_.take_stream();
  const auto snap = runner_.latest();
  if (listeners > 0 && (!batch.samples.empty() || snap->version != last_version_)) {
    batch.seq = ++sent_batches_;
    const codec::SamplesMessage message = codec::samples_message(batch, *snap, wall_ms);
    out.batch = std::make_shared<const std::string>(codec::batch_to_json(message));
    out.batch_binary = std::make_shared<const std::string>(codec::batch_to_binary(message));
    out.samples.reserve(batch.samples.size());
    for (const LightSample& s : batch.samples)
      out.samples.push_back({codec::foxglove::time_ns(s.c[LightSample::t]), codec::foxglove::sample_payload(s, batch.xi)});
    if (same_runs(batch, *snap)) {
      auto rows = [](const std::vector<LightSample>& in) {
        std::vector<StampedPayload> msgs;
        msgs.reserve(in.size());
        for (const LightSample& s : in)
          msgs.push_back({codec::foxglove::time_ns(s.c[LightSample::t]), codec::foxglove::run_sample_payload(s)});
        return msgs;
      };
      out.run_samples.push_back(rows(batch.samples));
      for (const std::vector<LightSample>& run : batch.runs) out.run_samples.push_back(rows(run));
    }
  }
  out.version = snap->version;
  out.runs = codec::foxglove::channel_runs(*snap);
  if (snap->version != last_version_) {
    // Any path may change the gains (REST, /ws, Foxglove, a schedule, a scenario load).
    std::string gains = codec::gains_to_json(snap->controller, snap->bounds).dump();
    if (gains != last_gains_) {
      if (!last_gains_.empty()) out.gains_changed = snap;
      last_gains_ = std::move(gains);
    }
  }
  last_version_ = snap->version;
  for (const runtime::RunnerEvent& e : runner_.events_since(last_event_)) {
    last_event_ = e.seq;
    out.events.push_back({e.seq, codec::foxglove::time_ns(e.t), std::make_shared<const std::string>(codec::event_to_json(e).dump())});
  }
  return out;
}

}  // namespace hstsim::http
