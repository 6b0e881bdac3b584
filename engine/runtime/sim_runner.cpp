#include "engine/runtime/sim_runner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/core/mode_label.hpp"
#include "engine/runtime/thread_name.hpp"

namespace hstsim::runtime {

namespace {

using Clock = WallClock;

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

const char* event_kind(SimEvent::Kind k) {
  switch (k) {
    case SimEvent::Kind::mode: return "mode";
    case SimEvent::Kind::fault_start: return "fault_start";
    case SimEvent::Kind::fault_end: return "fault_end";
    case SimEvent::Kind::gains: return "gains";
    case SimEvent::Kind::fault_injected: return "fault_injected";
    case SimEvent::Kind::fault_repaired: return "fault_repaired";
    case SimEvent::Kind::command_error: return "command_error";
    case SimEvent::Kind::diverged: return "diverged";
    case SimEvent::Kind::finished: return "finished";
  }
  return "event";
}

RunnerEvent control_event(const char* action, std::string text) {
  RunnerEvent e;
  e.kind = "control";
  e.action = action;
  e.text = std::move(text);
  return e;
}

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

/// At most `cap` of `in` into `out`: all of them if they fit, else per group the samples where e
/// is lowest and highest (in time order), so a dashboard still sees every spike.
void thin_to_peaks(const std::vector<LightSample>& in, std::size_t cap, std::vector<LightSample>& out) {
  const std::size_t n = in.size();
  if (n <= cap) {
    out.assign(in.begin(), in.end());
    return;
  }
  out.reserve(cap);
  const std::size_t groups = cap / 2;
  for (std::size_t g = 0; g < groups; ++g) {
    const std::size_t a = n * g / groups, z = n * (g + 1) / groups;
    std::size_t lo = a, hi = a;
    for (std::size_t i = a; i < z; ++i) {
      if (in[i].c[LightSample::e] < in[lo].c[LightSample::e]) lo = i;
      if (in[i].c[LightSample::e] > in[hi].c[LightSample::e]) hi = i;
    }
    out.push_back(in[std::min(lo, hi)]);
    if (lo != hi) out.push_back(in[std::max(lo, hi)]);
  }
}

constexpr std::size_t kLagSamples = 20000;
constexpr std::size_t kStreamCap = 200000;  // samples kept for dashboards if nobody takes them

}  // namespace

SimRunner::SimRunner(Scenario scenario, RunnerOptions options)
    : opt_(options), clock_(options.clock ? *options.clock : WallClock::steady()), history_(options.history) {
  base_ = std::move(scenario);
  lag_samples_.reserve(kLagSamples);
  reset_simulation();
  publish(clock_.now());
  thread_ = std::thread([this] {
    name_this_thread("hstsim-sim");
    loop();
  });
}

SimRunner::~SimRunner() { stop(); }

void SimRunner::stop() {
  {
    std::lock_guard lk(mu_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  // Unanswered commands are dropped now, while whatever their completions hold is still alive.
  std::deque<Queued> dropped;
  {
    std::lock_guard lk(mu_);
    dropped.swap(queue_);
  }
}

bool SimRunner::submit(RunnerCommand command, Completion done) {
  {
    std::lock_guard lk(mu_);
    if (stop_ || queue_.size() >= opt_.queue_capacity) {
      ++stats_.queue_full;
      return false;
    }
    queue_.push_back({std::move(command), std::move(done)});
  }
  wake_.notify_one();
  return true;
}

std::shared_ptr<const Snapshot> SimRunner::latest() const {
  std::lock_guard lk(mu_);
  return snapshot_;
}

HistoryColumns SimRunner::history(double t0, double t1, std::size_t max_points) const {
  std::lock_guard lk(mu_);
  HistoryColumns h = history_.query(t0, t1, max_points);
  h.xi = xi_size(base_.controller);
  return h;
}

StreamBatch SimRunner::take_stream() {
  StreamBatch b;
  const std::size_t cap = std::max<std::size_t>(opt_.stream_max_samples, 2);
  std::lock_guard lk(mu_);
  b.seq = ++stream_seq_;
  b.xi = xi_size(base_.controller);
  // Thinned here, under the lock, so that stream_ keeps its capacity: handing the buffer out
  // would make the simulation thread allocate (and page-fault) megabytes per batch at max speed.
  thin_to_peaks(stream_, cap, b.samples);
  b.skipped = stream_.size() - b.samples.size();
  stream_.clear();
  return b;
}

std::vector<RunnerEvent> SimRunner::events_since(std::uint64_t seq) const {
  std::lock_guard lk(mu_);
  std::vector<RunnerEvent> out;
  for (const RunnerEvent& e : events_)
    if (e.seq > seq) out.push_back(e);
  return out;
}

std::uint64_t SimRunner::last_event_seq() const {
  std::lock_guard lk(mu_);
  return event_seq_;
}

Scenario SimRunner::export_session() const { return export_recorded_session().scenario; }

SimRunner::RecordedSession SimRunner::export_recorded_session() const {
  std::lock_guard lk(mu_);
  const double t = history_.last_time();
  Scenario s = base_;
  // The file's own schedule comes first at equal times, as the live run applied it first.
  s.schedule.insert(s.schedule.end(), log_.begin(), log_.end());
  std::stable_sort(s.schedule.begin(), s.schedule.end(), [](const ScheduledCommand& a, const ScheduledCommand& b) { return a.at < b.at; });
  if (!log_.empty()) s.description = (s.description.empty() ? "" : s.description + " ") + "(live session export)";
  return {std::move(s), std::isnan(t) ? 0.0 : t};
}

RunnerStats SimRunner::stats() const {
  std::lock_guard lk(mu_);
  RunnerStats s = stats_;
  s.history_bytes = history_.memory_bytes();
  return s;
}

void SimRunner::add_event(RunnerEvent e) {
  // Caller holds no lock.
  e.t = sim_ ? sim_->time() : 0.0;
  std::lock_guard lk(mu_);
  e.seq = ++event_seq_;
  events_.push_back(std::move(e));
  while (events_.size() > opt_.event_capacity) events_.pop_front();
}

void SimRunner::drain_engine_events() {
  for (SimEvent& e : sim_->take_events()) {
    RunnerEvent r;
    r.t = e.t;
    r.kind = event_kind(e.kind);
    r.text = std::move(e.text);
    r.id = e.id;
    switch (e.kind) {
      case SimEvent::Kind::mode:
        r.mode = e.id + 1;
        r.label = mode_label(sim_->scenario(), static_cast<std::size_t>(e.id));
        break;
      case SimEvent::Kind::fault_start:
      case SimEvent::Kind::fault_end:
      case SimEvent::Kind::fault_injected:
      case SimEvent::Kind::fault_repaired:
        r.motor = e.motor;
        r.fault_kind = e.fault_kind;
        r.from = e.from;
        r.to = e.to;
        break;
      case SimEvent::Kind::gains: r.gains = std::move(e.gains); break;
      case SimEvent::Kind::command_error: r.error = std::move(e.error); break;
      case SimEvent::Kind::diverged: r.reason = sim_->status().reason; break;
      case SimEvent::Kind::finished: break;
    }
    std::lock_guard lk(mu_);
    r.seq = ++event_seq_;
    events_.push_back(std::move(r));
    while (events_.size() > opt_.event_capacity) events_.pop_front();
  }
}


void SimRunner::reset_simulation() {
  Scenario sc;
  {
    std::lock_guard lk(mu_);
    sc = base_;
    history_.clear();
    stream_.clear();
    log_.clear();
  }
  monitor_.reset();
  sim_ = std::make_unique<Simulation>(std::move(sc));
  monitor_ = std::make_unique<LyapunovMonitor>(*sim_);
  auto modes = std::make_shared<std::vector<ModeView>>();
  for (std::size_t i = 0; i < sim_->scenario().modes.size(); ++i) {
    const ModeSpec& m = sim_->scenario().modes[i];
    modes->push_back({m.at_position ? kNaN : m.from, m.at_position, mode_label(sim_->scenario(), i)});
  }
  modes_ = std::move(modes);
  running_ = false;
  pending_records_.clear();
  next_record_t_ = 0.0;
  record();
  flush_records();
  drain_engine_events();
}

void SimRunner::record() {
  const double t = sim_->time();
  const double dt = opt_.history.interval;
  if (t < next_record_t_ - 1e-9 * dt) return;
  sim_->light_sample(light_);
  monitor_->annotate(light_);
  pending_records_.push_back(light_);
  last_record_t_ = t;
  next_record_t_ = (std::floor(t / dt + 1e-6) + 1.0) * dt;
  // Hand over in small pieces: a long step command must not hold megabytes here and then the
  // readers' lock while it copies them.
  if (pending_records_.size() >= 4096) flush_records();
}

void SimRunner::rerecord() {
  // A replay applies a scheduled command in the boundary before it samples, so the sample at a
  // command's instant is the state after it; the history must say the same.
  if (sim_->time() != last_record_t_) return;
  sim_->light_sample(light_);
  monitor_->annotate(light_);
  if (!pending_records_.empty()) {
    pending_records_.back() = light_;
    return;
  }
  std::lock_guard lk(mu_);
  history_.replace_last(light_);
  if (!stream_.empty() && stream_.back().c[LightSample::t] == last_record_t_) stream_.back() = light_;
}

void SimRunner::flush_records() {
  if (pending_records_.empty()) return;
  std::lock_guard lk(mu_);
  for (const LightSample& s : pending_records_) history_.append(s);
  if (stream_.size() + pending_records_.size() > kStreamCap) stream_.clear();  // nobody is taking them
  stream_.insert(stream_.end(), pending_records_.begin(), pending_records_.end());
  pending_records_.clear();
}

std::uint64_t SimRunner::run_burst(std::uint64_t max_steps, double target, Clock::time_point deadline) {
  std::uint64_t n = 0;
  while (n < max_steps && !sim_->done() && sim_->time() < target) {
    sim_->step();
    record();
    if ((++n & 63) == 0 && clock_.now() >= deadline) break;
  }
  std::lock_guard lk(mu_);
  stats_.steps += n;
  return n;
}

double SimRunner::realtime_factor(double sim_t, WallClock::time_point now) {
  // Over the last second of wall time.
  rtf_window_.emplace_back(now, sim_t);
  while (rtf_window_.size() > 2 && now - rtf_window_.front().first > std::chrono::seconds(1)) rtf_window_.pop_front();
  const double wall = std::chrono::duration<double>(now - rtf_window_.front().first).count();
  return running_ && wall > 0.05 ? (sim_t - rtf_window_.front().second) / wall : 0.0;
}

void SimRunner::publish(WallClock::time_point now) {
  auto s = std::make_shared<Snapshot>();
  const Simulation& sim = *sim_;
  const Scenario& sc = sim.scenario();
  s->t = sim.time();
  s->running = running_;
  s->speed = pacer_.max() ? 0.0 : pacer_.factor();
  s->max_speed = pacer_.max();
  s->scenario = sc.name;
  s->status = sim.status();
  s->sample = sim.sample();
  monitor_->annotate(s->sample);
  for (const FaultSpec& f : sim.faults()) s->faults.push_back({f, f.active_at(s->t), f.from > s->t && f.to > f.from, f.to <= f.from});
  s->controller = sim.controller();
  s->bounds = sim.bounds();
  s->motors = sc.train.motors;
  s->steps = sim.steps();
  s->output_every = sc.output_every;
  s->duration = sc.duration;
  s->modes = modes_;

  s->realtime_factor = realtime_factor(s->t, now);

  std::lock_guard lk(mu_);
  s->version = ++snapshot_version_;
  stats_.realtime_factor = s->realtime_factor;
  snapshot_ = std::move(s);
}

CommandResult SimRunner::apply(Queued& q) {
  CommandResult r;
  r.seq = ++command_seq_;
  r.t = sim_->time();
  std::optional<Error> refused = std::visit(Overloaded{
                                                [&](Control& c) { return control(c); },
                                                [&](Speed& s) { return set_speed(s); },
                                                [&](LoadScenario& l) { return load(std::move(l.scenario)); },
                                                [&](Command& c) { return engine_command(c, r.fault_id); },
                                            },
                                            q.command);
  if (refused) {
    r.ok = false;
    r.error = std::move(*refused);
  }
  {
    std::lock_guard lk(mu_);
    ++stats_.commands;
    if (!r.ok) ++stats_.commands_refused;
  }
  flush_records();
  drain_engine_events();
  return r;
}

std::optional<Error> SimRunner::control(const Control& c) {
  switch (c.action) {
    case Control::Action::start:
      if (sim_->done())
        return Error{ErrorKind::conflict, "action",
                     std::string("the run has ") + (sim_->status().state == RunState::diverged ? "diverged" : "finished") +
                         "; reset it first"};
      running_ = true;
      pacer_.anchor(sim_->time(), clock_.now());
      rtf_window_.clear();
      add_event(control_event("start", "started"));
      return std::nullopt;
    case Control::Action::pause:
      running_ = false;
      add_event(control_event("pause", "paused"));
      return std::nullopt;
    case Control::Action::step:
      return step_now(c.steps);
    case Control::Action::reset:
      reset_simulation();
      add_event(control_event("reset", "reset"));
      return std::nullopt;
  }
  return std::nullopt;
}

std::optional<Error> SimRunner::step_now(std::uint64_t steps) {
  running_ = false;
  if (sim_->done()) return Error{ErrorKind::conflict, "action", "the run has ended; reset it first"};
  // A long step command is one command (nothing else applies before it ends), but readers
  // still see it progress: bursts of 20 ms, each followed by a publication.
  std::uint64_t n = 0;
  for (;;) {
    n += run_burst(steps - n, kInf, clock_.now() + std::chrono::milliseconds(20));
    if (n == steps || sim_->done()) break;
    flush_records();
    publish(clock_.now());
  }
  RunnerEvent stepped = control_event("step", "stepped " + std::to_string(n) + (n == 1 ? " step" : " steps"));
  stepped.steps = n;
  add_event(std::move(stepped));
  return std::nullopt;
}

std::optional<Error> SimRunner::set_speed(const Speed& s) {
  pacer_.set_speed(s.factor, s.max);
  pacer_.anchor(sim_->time(), clock_.now());
  rtf_window_.clear();
  RunnerEvent e;
  e.kind = "speed";
  e.text = s.max ? "speed max" : "speed " + fmt(s.factor) + "x";
  if (!s.max) e.speed = s.factor;
  add_event(std::move(e));
  return std::nullopt;
}

std::optional<Error> SimRunner::load(Scenario scenario) {
  const std::string name = scenario.name;
  {
    std::lock_guard lk(mu_);
    base_ = std::move(scenario);
  }
  reset_simulation();
  RunnerEvent e;
  e.kind = "scenario";
  e.text = "loaded " + name;
  e.scenario = name;
  add_event(std::move(e));
  return std::nullopt;
}

std::optional<Error> SimRunner::engine_command(Command& c, int& fault_id) {
  auto* inj = std::get_if<InjectFault>(&c);
  if (inj && std::isnan(inj->fault.from)) inj->fault.from = sim_->time();
  if (auto err = sim_->apply(c)) return err;
  double at = sim_->time();
  if (inj) {
    fault_id = sim_->faults().back().id;
    inj->fault.id = fault_id;
    at = inj->fault.from;  // equivalent, and replayable: nothing changes before it starts
  }
  rerecord();
  std::lock_guard lk(mu_);
  log_.push_back({at, c});
  return std::nullopt;
}

void SimRunner::loop() {
  last_publish_ = clock_.now();
  for (;;) {
    if (!apply_queued()) return;
    // One reading of the clock for the pass: the burst's target and the snapshot that shows it
    // agree on what "now" is, even when the clock moves in between.
    const auto now = clock_.now();
    const bool was_running = running_;
    if (running_ && !sim_->done()) advance_paced(now);
    publish_if_due(now, was_running && !running_);
    if (!wait_for_work()) return;
  }
}

bool SimRunner::apply_queued() {
  std::deque<Queued> batch;
  {
    std::lock_guard lk(mu_);
    if (stop_) return false;
    batch.swap(queue_);
  }
  if (batch.empty()) return true;
  std::vector<CommandResult> results;
  results.reserve(batch.size());
  for (Queued& q : batch) results.push_back(apply(q));
  // Answer after publishing, so that a client reading the state after its answer sees it.
  last_publish_ = clock_.now();
  publish(last_publish_);
  for (std::size_t i = 0; i < batch.size(); ++i)
    if (batch[i].done) batch[i].done(results[i]);
  return true;
}

void SimRunner::advance_paced(WallClock::time_point now) {
  double target = kInf;
  if (!pacer_.max()) {
    if (pacer_.resync_if_behind(sim_->time(), now)) {
      std::lock_guard lk(mu_);
      ++stats_.pacing_resyncs;
    }
    target = pacer_.target(now);
  }
  const std::uint64_t steps = run_burst(std::numeric_limits<std::uint64_t>::max(), target, now + opt_.burst);
  // Pacing error in wall milliseconds, after each burst that stepped: how far the run is from
  // where the clock now says it should be.
  if (!pacer_.max() && steps > 0) record_lag(std::abs(pacer_.target(clock_.now()) - sim_->time()) / pacer_.factor() * 1e3);
  flush_records();
  drain_engine_events();
  if (sim_->done()) running_ = false;
}

void SimRunner::record_lag(double lag_ms) {
  if (lag_samples_.size() < kLagSamples) {
    lag_samples_.push_back(lag_ms);
  } else {
    lag_samples_[lag_next_] = lag_ms;
    lag_next_ = (lag_next_ + 1) % kLagSamples;
  }
}

void SimRunner::publish_if_due(WallClock::time_point now, bool stopped) {
  // Fresh snapshots at 50 Hz while running, and one more when the run stops by itself.
  if (!(running_ && now - last_publish_ >= std::chrono::milliseconds(20)) && !stopped) return;
  if (!lag_samples_.empty()) {
    std::vector<double> lags = lag_samples_;
    const std::size_t k = static_cast<std::size_t>(0.99 * (lags.size() - 1));
    std::nth_element(lags.begin(), lags.begin() + k, lags.end());
    std::lock_guard lk(mu_);
    stats_.pacing_p99_ms = lags[k];
  }
  last_publish_ = now;
  publish(now);
}

bool SimRunner::wait_for_work() {
  std::unique_lock lk(mu_);
  if (stop_) return false;
  if (!queue_.empty()) return true;
  if (!running_ || sim_->done()) {
    clock_.wait_until(lk, wake_, clock_.now() + std::chrono::milliseconds(50));
  } else if (!pacer_.max()) {
    // Sleep until the next step is due (at most 2 ms, so that snapshots stay fresh).
    const auto due = pacer_.due(sim_->time() + sim_->scenario().dt);
    clock_.wait_until(lk, wake_, std::min(due, clock_.now() + std::chrono::milliseconds(2)));
  }
  return true;
}

}  // namespace hstsim::runtime
