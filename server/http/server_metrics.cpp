#include "server/http/server_metrics.hpp"

#include <prometheus/counter.h>
#include <prometheus/gauge.h>
#include <prometheus/histogram.h>
#include <prometheus/metric_family.h>
#include <prometheus/registry.h>
#include <prometheus/text_serializer.h>

#include <vector>

#include "server/http/session_registry.hpp"

#include "engine/runtime/sim_runner.hpp"

namespace hstsim::http {

using namespace prometheus;

namespace {
Gauge* gauge(Registry& r, const char* name, const char* help) { return &BuildGauge().Name(name).Help(help).Register(r).Add({}); }
Counter* counter(Registry& r, const char* name, const char* help, Labels labels = {}) {
  return &BuildCounter().Name(name).Help(help).Register(r).Add(labels);
}

/// One unlabelled series of a figure the runner keeps itself (it counts on the simulation thread,
/// so these are read at scrape rather than mirrored into the registry).
MetricFamily sampled(const char* name, const char* help, MetricType type, double value) {
  ClientMetric m;
  if (type == MetricType::Counter) m.counter.value = value;
  else m.gauge.value = value;
  return {name, help, type, {m}};
}

/// The runner's figures. The counters only grow for the life of the process (a reset of the run
/// does not reset them), so rate() over them is meaningful.
std::vector<MetricFamily> runner_families(const runtime::RunnerStats& s) {
  auto count = [](std::uint64_t n) { return static_cast<double>(n); };
  return {
      sampled("hstsim_sim_steps_total", "Integrator steps since the server started", MetricType::Counter, count(s.steps)),
      sampled("hstsim_commands_total", "Commands applied or refused by the simulation thread", MetricType::Counter,
              count(s.commands)),
      sampled("hstsim_commands_refused_total", "Commands the simulation refused", MetricType::Counter, count(s.commands_refused)),
      sampled("hstsim_command_queue_full_total", "Commands refused because the queue was full", MetricType::Counter,
              count(s.queue_full)),
      sampled("hstsim_pacing_resyncs_total", "Times pacing fell behind and re-anchored", MetricType::Counter,
              count(s.pacing_resyncs)),
      sampled("hstsim_realtime_factor", "Simulated seconds per wall second over the last second", MetricType::Gauge,
              s.realtime_factor),
      sampled("hstsim_pacing_error_p99_seconds", "99th percentile of the pacing error |target - simulated| in wall seconds",
              MetricType::Gauge, s.pacing_p99_ms / 1000.0),
      sampled("hstsim_history_bytes", "Memory held by the history store", MetricType::Gauge, count(s.history_bytes)),
  };
}
/// The sessions clients created (POST /api/sessions), the root session aside.
std::vector<MetricFamily> session_families(const SessionCounts& n) {
  auto count = [](std::uint64_t v) { return static_cast<double>(v); };
  return {
      sampled("hstsim_sessions_open", "Sessions clients created that are open now", MetricType::Gauge, count(n.open)),
      sampled("hstsim_sessions_created_total", "Sessions created", MetricType::Counter, count(n.created)),
      sampled("hstsim_sessions_expired_total", "Sessions ended for being idle", MetricType::Counter, count(n.expired)),
      sampled("hstsim_sessions_refused_total", "Session creations refused at the cap", MetricType::Counter, count(n.refused)),
  };
}

}  // namespace

ServerMetrics::ServerMetrics() : registry_(std::make_shared<Registry>()) {
  Registry& r = *registry_;
  requests_ = &BuildCounter().Name("hstsim_http_requests_total").Help("HTTP requests by route and status").Register(r);
  latency_ = &BuildHistogram().Name("hstsim_http_request_duration_seconds").Help("HTTP request latency by route").Register(r);
  clients_gauge_ = gauge(r, "hstsim_ws_clients", "Open WebSocket sessions");
  batches_sent_ = counter(r, "hstsim_ws_batches_sent_total", "Sample batches written to WebSocket clients");
  batches_dropped_ = counter(r, "hstsim_ws_batches_dropped_total", "Sample batches a slow client lost (replaced by a newer one)");
  // Around the 33 ms period and the 50 ms a viewer's gaps should stay under (issue 27).
  tick_interval_ = &BuildHistogram().Name("hstsim_ws_tick_interval_seconds").Help("Time between two ticks of the WebSocket stream").Register(r).Add(
      {}, Histogram::BucketBoundaries{0.03, 0.033, 0.035, 0.04, 0.05, 0.075, 0.1, 0.2, 0.5});
  tick_delivery_ = &BuildHistogram()
                        .Name("hstsim_ws_tick_delivery_seconds")
                        .Help("Time from a tick's batch to the last client's write of it (or its drop)")
                        .Register(r)
                        .Add({}, Histogram::BucketBoundaries{0.001, 0.002, 0.005, 0.01, 0.02, 0.03, 0.05, 0.1, 0.2, 0.5, 1.0});
  auto& renders = BuildCounter().Name("hstsim_renders_total").Help("Snapshot renders by result").Register(r);
  renders_ok_ = &renders.Add({{"result", "ok"}});
  renders_failed_ = &renders.Add({{"result", "error"}});
  render_seconds_ = &BuildHistogram().Name("hstsim_render_duration_seconds").Help("Snapshot render and encode time").Register(r).Add(
      {}, Histogram::BucketBoundaries{0.005, 0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0});
}

ServerMetrics::~ServerMetrics() = default;

ServerMetrics::RouteSeries ServerMetrics::series(std::string_view route, int status) {
  std::lock_guard lk(series_mu_);
  auto by_route = series_.find(route);
  if (by_route == series_.end()) by_route = series_.emplace(std::string(route), std::map<int, RouteSeries>()).first;
  auto it = by_route->second.find(status);
  if (it == by_route->second.end()) {
    static const Histogram::BucketBoundaries bounds{0.0005, 0.001, 0.002, 0.005, 0.01, 0.02, 0.05, 0.1, 0.5, 1.0};
    it = by_route->second
             .emplace(status, RouteSeries{&requests_->Add({{"route", std::string(route)}, {"code", std::to_string(status)}}),
                                          &latency_->Add({{"route", std::string(route)}}, bounds)})
             .first;
  }
  return it->second;
}

void ServerMetrics::request(const RouteSeries& s, double seconds) {
  s.requests->Increment();
  s.latency->Observe(seconds);
}

void ServerMetrics::ws_opened() { clients_gauge_->Set(static_cast<double>(++clients_)); }
void ServerMetrics::ws_closed() { clients_gauge_->Set(static_cast<double>(--clients_)); }
void ServerMetrics::ws_batch_sent(std::size_t clients) { batches_sent_->Increment(static_cast<double>(clients)); }
void ServerMetrics::ws_batch_dropped() {
  ++dropped_;
  batches_dropped_->Increment();
}
void ServerMetrics::ws_tick_interval(double seconds) { tick_interval_->Observe(seconds); }
void ServerMetrics::ws_tick_delivered(double seconds) { tick_delivery_->Observe(seconds); }
void ServerMetrics::render(bool ok, double seconds) {
  (ok ? renders_ok_ : renders_failed_)->Increment();
  if (ok) render_seconds_->Observe(seconds);
}

std::string ServerMetrics::scrape(const runtime::RunnerStats* s, const SessionCounts& sessions) {
  std::vector<MetricFamily> families = registry_->Collect();
  if (s)
    for (MetricFamily& f : runner_families(*s)) families.push_back(std::move(f));
  for (MetricFamily& f : session_families(sessions)) families.push_back(std::move(f));
  return TextSerializer().Serialize(families);
}

}  // namespace hstsim::http
