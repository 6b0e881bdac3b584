#include "server/http/server_metrics.hpp"

#include <prometheus/counter.h>
#include <prometheus/gauge.h>
#include <prometheus/histogram.h>
#include <prometheus/registry.h>
#include <prometheus/text_serializer.h>

#include "engine/runtime/sim_runner.hpp"

namespace hstsim::http {

using namespace prometheus;

namespace {
Gauge* gauge(Registry& r, const char* name, const char* help) { return &BuildGauge().Name(name).Help(help).Register(r).Add({}); }
Counter* counter(Registry& r, const char* name, const char* help, Labels labels = {}) {
  return &BuildCounter().Name(name).Help(help).Register(r).Add(labels);
}
}  // namespace

ServerMetrics::ServerMetrics() : registry_(std::make_shared<Registry>()) {
  Registry& r = *registry_;
  requests_ = &BuildCounter().Name("hstsim_http_requests_total").Help("HTTP requests by route and status").Register(r);
  latency_ = &BuildHistogram().Name("hstsim_http_request_duration_seconds").Help("HTTP request latency by route").Register(r);
  clients_gauge_ = gauge(r, "hstsim_ws_clients", "Open WebSocket sessions");
  batches_sent_ = counter(r, "hstsim_ws_batches_sent_total", "Sample batches written to WebSocket clients");
  batches_dropped_ = counter(r, "hstsim_ws_batches_dropped_total", "Sample batches a slow client lost (replaced by a newer one)");
  auto& renders = BuildCounter().Name("hstsim_renders_total").Help("Snapshot renders by result").Register(r);
  renders_ok_ = &renders.Add({{"result", "ok"}});
  renders_failed_ = &renders.Add({{"result", "error"}});
  render_seconds_ = &BuildHistogram().Name("hstsim_render_duration_seconds").Help("Snapshot render and encode time").Register(r).Add(
      {}, Histogram::BucketBoundaries{0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0});
  steps_ = gauge(r, "hstsim_sim_steps_total", "Integrator steps since the server started");
  rtf_ = gauge(r, "hstsim_realtime_factor", "Simulated seconds per wall second over the last second");
  commands_ = gauge(r, "hstsim_commands_total", "Commands applied or refused by the simulation thread");
  commands_refused_ = gauge(r, "hstsim_commands_refused_total", "Commands the simulation refused");
  queue_full_ = gauge(r, "hstsim_command_queue_full_total", "Commands refused because the queue was full");
  resyncs_ = gauge(r, "hstsim_pacing_resyncs_total", "Times pacing fell behind and re-anchored");
  pacing_p99_ = gauge(r, "hstsim_pacing_error_p99_milliseconds", "99th percentile of the pacing error");
  history_bytes_ = gauge(r, "hstsim_history_bytes", "Memory held by the history store");
}

ServerMetrics::~ServerMetrics() = default;

void ServerMetrics::request(const std::string& route, int status, double seconds) {
  requests_->Add({{"route", route}, {"code", std::to_string(status)}}).Increment();
  static const Histogram::BucketBoundaries bounds{0.0005, 0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.5, 1.0};
  latency_->Add({{"route", route}}, bounds).Observe(seconds);
}

void ServerMetrics::ws_opened() { clients_gauge_->Set(static_cast<double>(++clients_)); }
void ServerMetrics::ws_closed() { clients_gauge_->Set(static_cast<double>(--clients_)); }
void ServerMetrics::ws_batch_sent(std::size_t clients) { batches_sent_->Increment(static_cast<double>(clients)); }
void ServerMetrics::ws_batch_dropped() {
  ++dropped_;
  batches_dropped_->Increment();
}
void ServerMetrics::render(bool ok, double seconds) {
  (ok ? renders_ok_ : renders_failed_)->Increment();
  if (ok) render_seconds_->Observe(seconds);
}

std::string ServerMetrics::scrape(const runtime::RunnerStats& s) {
  steps_->Set(static_cast<double>(s.steps));
  rtf_->Set(s.realtime_factor);
  commands_->Set(static_cast<double>(s.commands));
  commands_refused_->Set(static_cast<double>(s.commands_refused));
  queue_full_->Set(static_cast<double>(s.queue_full));
  resyncs_->Set(static_cast<double>(s.pacing_resyncs));
  pacing_p99_->Set(s.pacing_p99_ms);
  history_bytes_->Set(static_cast<double>(s.history_bytes));
  return TextSerializer().Serialize(registry_->Collect());
}

}  // namespace hstsim::http
