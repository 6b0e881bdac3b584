#include "engine/runtime/sim_runner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "engine/core/gain_rules.hpp"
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

/// The rows of `lanes` (each lane row for row at the same times) that a batch keeps: all of them
/// if they fit in `cap`, else per group the rows where each lane's e is lowest and highest (in
/// time order), so that a dashboard still sees every run's spikes. One lane keeps at most `cap`.
void peak_rows(const std::vector<std::vector<LightSample>>& lanes, std::size_t cap, std::vector<std::size_t>& out) {
  out.clear();
  const std::size_t n = lanes.front().size();
  if (n <= cap) {
    for (std::size_t i = 0; i < n; ++i) out.push_back(i);
    return;
  }
  const std::size_t groups = cap / 2;
  for (std::size_t g = 0; g < groups; ++g) {
    const std::size_t a = n * g / groups, z = n * (g + 1) / groups;
    const std::size_t first = out.size();
    for (const std::vector<LightSample>& in : lanes) {
      std::size_t lo = a, hi = a;
      for (std::size_t i = a; i < z; ++i) {
        if (in[i].c[LightSample::e] < in[lo].c[LightSample::e]) lo = i;
        if (in[i].c[LightSample::e] > in[hi].c[LightSample::e]) hi = i;
      }
      out.push_back(lo);
      out.push_back(hi);
    }
    std::sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end());
    out.erase(std::unique(out.begin() + static_cast<std::ptrdiff_t>(first), out.end()), out.end());
  }
}

LightSample ended_row(double t) {
  LightSample s;
  s.c.fill(kNaN);
  s.c[LightSample::t] = t;
  return s;
}

/// Whether an event of one run of a comparison is that run's own (the others share the rest:
/// the same faults at the same times, the same modes by time).
bool own_event(const SimEvent& e, const Scenario& sc) {
  switch (e.kind) {
    case SimEvent::Kind::diverged:
    case SimEvent::Kind::finished:
    case SimEvent::Kind::gains:
    case SimEvent::Kind::command_error: return true;
    case SimEvent::Kind::mode: return sc.modes[static_cast<std::size_t>(e.id)].at_position.has_value();
    default: return false;
  }
}

constexpr std::size_t kLagSamples = 20000;
constexpr std::size_t kStreamCap = 200000;  // samples kept for dashboards if nobody takes them

}  // namespace

SimRunner::SimRunner(LoadScenario initial, RunnerOptions options)
    : opt_(options), clock_(options.clock ? *options.clock : WallClock::steady()) {
  base_ = std::move(initial.scenario);
  compare_ = std::move(initial.compare);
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

HistoryColumns SimRunner::history(std::size_t run, double t0, double t1, std::size_t max_points) const {
  std::lock_guard lk(mu_);
  if (run >= histories_.size()) return {};
  return query_history(run, t0, t1, max_points);
}

std::vector<SimRunner::RunHistory> SimRunner::histories(double t0, double t1, std::size_t max_points) const {
  std::lock_guard lk(mu_);
  std::vector<RunHistory> out;
  out.reserve(histories_.size());
  for (std::size_t run = 0; run < histories_.size(); ++run)
    out.push_back({compare_.empty() ? std::string() : compare_[run].name, query_history(run, t0, t1, max_points)});
  return out;
}

HistoryColumns SimRunner::query_history(std::size_t run, double t0, double t1, std::size_t max_points) const {
  HistoryColumns h = histories_[run].query(t0, t1, max_points);
  h.xi = xi_size(controller_of(run));
  return h;
}

const ControllerSpec& SimRunner::controller_of(std::size_t run) const {
  return compare_.empty() ? base_.controller : compare_[run].scenario.controller;
}

std::vector<std::string> SimRunner::run_names() const {
  std::lock_guard lk(mu_);
  std::vector<std::string> names;
  for (const CompareRun& r : compare_) names.push_back(r.name);
  return names;
}

StreamBatch SimRunner::take_stream() {
  StreamBatch b;
  const std::size_t cap = std::max<std::size_t>(opt_.stream_max_samples, 2);
  std::vector<std::size_t> rows;
  std::lock_guard lk(mu_);
  b.seq = ++stream_seq_;
  b.xi = xi_size(controller_of(0));
  // Thinned here, under the lock, so that the streams keep their capacity: handing the buffers
  // out would make the simulation thread allocate (and page-fault) megabytes per batch at max speed.
  peak_rows(streams_, cap, rows);
  auto pick = [&rows](const std::vector<LightSample>& in, std::vector<LightSample>& out) {
    out.reserve(rows.size());
    for (std::size_t i : rows) out.push_back(in[i]);
  };
  pick(streams_.front(), b.samples);
  if (!compare_.empty()) b.primary = compare_.front().name;
  for (std::size_t k = 1; k < streams_.size(); ++k) {
    b.run_names.push_back(compare_[k].name);
    pick(streams_[k], b.runs.emplace_back());
  }
  b.skipped = streams_.front().size() - b.samples.size();
  for (std::vector<LightSample>& s : streams_) s.clear();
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
  double t = 0.0;
  for (const HistoryStore& h : histories_)
    if (const double last = h.last_time(); !std::isnan(last)) t = std::max(t, last);
  auto with_log = [this](Scenario s) {
    // The file's own schedule comes first at equal times, as the live run applied it first.
    s.schedule.insert(s.schedule.end(), log_.begin(), log_.end());
    std::stable_sort(s.schedule.begin(), s.schedule.end(), [](const ScheduledCommand& a, const ScheduledCommand& b) { return a.at < b.at; });
    if (!log_.empty()) s.description = (s.description.empty() ? "" : s.description + " ") + "(live session export)";
    return s;
  };
  RecordedSession r{with_log(base_), t, {}};
  for (const CompareRun& c : compare_) r.compare.push_back({c.name, with_log(c.scenario)});
  return r;
}

SimRunner::RecordedSession SimRunner::loaded_session() const {
  std::lock_guard lk(mu_);
  return {base_, 0.0, compare_};
}

RunnerStats SimRunner::stats() const {
  std::lock_guard lk(mu_);
  RunnerStats s = stats_;
  s.history_bytes = 0;
  for (const HistoryStore& h : histories_) s.history_bytes += h.memory_bytes();
  return s;
}

void SimRunner::add_event(RunnerEvent e) {
  // Caller holds no lock.
  e.t = lanes_.empty() ? 0.0 : time();
  std::lock_guard lk(mu_);
  e.seq = ++event_seq_;
  events_.push_back(std::move(e));
  while (events_.size() > opt_.event_capacity) events_.pop_front();
}

void SimRunner::drain_engine_events() {
  for (std::size_t i = 0; i < lanes_.size(); ++i) drain_engine_events(i);
}

bool SimRunner::tells_shared(std::size_t lane, double t) const {
  for (std::size_t j = 0; j < lane; ++j)
    if (!lanes_[j].sim->done() || lanes_[j].sim->status().t >= t) return false;
  return true;
}

void SimRunner::drain_engine_events(std::size_t index) {
  Lane& lane = lanes_[index];
  const Simulation& sim = *lane.sim;
  for (SimEvent& e : lane.sim->take_events()) {
    // What all runs share is told once: by the first run that was still going at the time.
    const bool own = !compare_.empty() && own_event(e, sim.scenario());
    if (!own && !tells_shared(index, e.t)) continue;
    RunnerEvent r;
    if (own) r.run = lane.name;
    r.t = e.t;
    r.kind = event_kind(e.kind);
    r.text = std::move(e.text);
    r.id = e.id;
    switch (e.kind) {
      case SimEvent::Kind::mode:
        r.mode = e.id + 1;
        r.label = mode_label(sim.scenario(), static_cast<std::size_t>(e.id));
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
      case SimEvent::Kind::diverged: r.reason = sim.status().reason; break;
      case SimEvent::Kind::finished: break;
    }
    std::lock_guard lk(mu_);
    r.seq = ++event_seq_;
    events_.push_back(std::move(r));
    while (events_.size() > opt_.event_capacity) events_.pop_front();
  }
}


void SimRunner::reset_simulation() {
  std::vector<std::pair<std::string, Scenario>> runs;
  {
    std::lock_guard lk(mu_);
    if (compare_.empty()) runs.emplace_back("", base_);
    for (const CompareRun& c : compare_) runs.emplace_back(c.name, c.scenario);
    if (histories_.size() != runs.size()) histories_.assign(runs.size(), HistoryStore(opt_.history));
    for (HistoryStore& h : histories_) h.clear();
    streams_.resize(runs.size());
    for (std::vector<LightSample>& st : streams_) st.clear();
    log_.clear();
  }
  lanes_.clear();  // each lane's monitor goes before its simulation (member order)
  for (auto& [name, sc] : runs) {
    Lane& lane = lanes_.emplace_back();
    lane.name = name;
    lane.sim = std::make_unique<Simulation>(std::move(sc));
    lane.monitor = std::make_unique<LyapunovMonitor>(*lane.sim);
    lane.unmetered = 0.0;
  }
  const Scenario& primary = lanes_.front().sim->scenario();
  auto modes = std::make_shared<std::vector<ModeView>>();
  for (std::size_t i = 0; i < primary.modes.size(); ++i) {
    const ModeSpec& m = primary.modes[i];
    modes->push_back({m.at_position ? kNaN : m.from, m.at_position, mode_label(primary, i)});
  }
  modes_ = std::move(modes);
  running_ = false;
  pending_stream_.assign(lanes_.size(), {});
  for (Lane& lane : lanes_) record(lane);
  record_stream_row(time());
  flush_records();
  drain_engine_events();
}

SimRunner::Lane& SimRunner::lead() {
  for (Lane& lane : lanes_)
    if (!lane.sim->done()) return lane;
  return lanes_.front();
}

double SimRunner::time() const {
  double t = lanes_.front().sim->time();
  for (const Lane& lane : lanes_) t = std::max(t, lane.sim->time());
  return t;
}

bool SimRunner::all_done() const {
  return std::all_of(lanes_.begin(), lanes_.end(), [](const Lane& l) { return l.sim->done(); });
}

bool SimRunner::record(Lane& lane) {
  const double t = lane.sim->time();
  const double dt = opt_.history.interval;
  if (t < lane.next_record_t - 1e-9 * dt) return false;
  lane.sim->light_sample(lane.light);
  lane.monitor->annotate(lane.light);
  lane.pending.push_back(lane.light);
  lane.last_record_t = t;
  lane.next_record_t = (std::floor(t / dt + 1e-6) + 1.0) * dt;
  // Hand over in small pieces: a long step command must not hold megabytes here and then the
  // readers' lock while it copies them.
  if (lane.pending.size() >= 4096) flush_records();
  return true;
}

void SimRunner::record_stream_row(double t) {
  if (lanes_.size() == 1) return;  // one run's rows are its history records (flush_records)
  for (std::size_t i = 0; i < lanes_.size(); ++i)
    pending_stream_[i].push_back(lanes_[i].last_record_t == t ? lanes_[i].light : ended_row(t));
}

void SimRunner::step_round() {
  const bool metered = !compare_.empty();  // the live metrics of a comparison's runs
  auto step = [metered](Lane& lane) {
    if (metered && lane.unmetered) lane.metrics.add(*lane.sim, *lane.unmetered);
    lane.sim->step();
    lane.unmetered = lane.sim->last_step();
  };
  Lane& first = lead();
  step(first);
  const bool recorded = record(first);
  const double t = first.sim->time();
  // The others catch up: equal grids put them at the same time, except around a mode by
  // position, where a run's extra step to its crossing may put it a step ahead for a round.
  for (Lane& lane : lanes_) {
    if (&lane == &first) continue;
    while (!lane.sim->done() && lane.sim->time() < t - 1e-9 * lane.sim->scenario().dt) {
      step(lane);
      record(lane);
    }
  }
  if (recorded) record_stream_row(t);
}

void SimRunner::rerecord() {
  // A replay applies a scheduled command in the boundary before it samples, so the sample at a
  // command's instant is the state after it; the history must say the same.
  std::vector<std::size_t> handed_over;  // lanes whose record at this instant the readers have
  for (std::size_t i = 0; i < lanes_.size(); ++i) {
    Lane& lane = lanes_[i];
    if (lane.sim->time() != lane.last_record_t) continue;
    lane.sim->light_sample(lane.light);
    lane.monitor->annotate(lane.light);
    std::vector<LightSample>& rows = pending_stream_[i];
    if (!rows.empty() && rows.back().c[LightSample::t] == lane.last_record_t) rows.back() = lane.light;
    if (!lane.pending.empty()) {
      lane.pending.back() = lane.light;
    } else {
      handed_over.push_back(i);
    }
  }
  if (handed_over.empty()) return;
  std::lock_guard lk(mu_);
  for (std::size_t i : handed_over) {
    const Lane& lane = lanes_[i];
    histories_[i].replace_last(lane.light);
    std::vector<LightSample>& rows = streams_[i];
    if (!rows.empty() && rows.back().c[LightSample::t] == lane.last_record_t) rows.back() = lane.light;
  }
}

void SimRunner::flush_records() {
  // Without a comparison the stream rows are the run's history records, row for row: one vector
  // serves both (a second would copy every record once more on the hot path).
  auto stream_rows = [this](std::size_t i) -> const std::vector<LightSample>& {
    return lanes_.size() == 1 ? lanes_[i].pending : pending_stream_[i];
  };
  const bool any = std::any_of(lanes_.begin(), lanes_.end(), [](const Lane& l) { return !l.pending.empty(); }) ||
                   !stream_rows(0).empty();
  if (!any) return;
  std::lock_guard lk(mu_);
  // The streams stay row for row: they are cleared and filled together.
  const bool untaken = streams_.front().size() + stream_rows(0).size() > kStreamCap;  // nobody is taking them
  for (std::size_t i = 0; i < lanes_.size(); ++i) {
    if (untaken) streams_[i].clear();
    streams_[i].insert(streams_[i].end(), stream_rows(i).begin(), stream_rows(i).end());
    pending_stream_[i].clear();
  }
  for (std::size_t i = 0; i < lanes_.size(); ++i) {
    for (const LightSample& s : lanes_[i].pending) histories_[i].append(s);
    lanes_[i].pending.clear();
  }
}

std::uint64_t SimRunner::run_burst(std::uint64_t max_steps, double target, Clock::time_point deadline) {
  std::uint64_t n = 0;
  while (n < max_steps && !all_done() && time() < target) {
    step_round();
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

std::vector<RunView> SimRunner::run_views() const {
  std::vector<RunView> views;
  if (compare_.empty()) return views;
  for (const Lane& lane : lanes_) {
    RunView& v = views.emplace_back();
    v.name = lane.name;
    v.controller = lane.sim->controller();
    v.status = lane.sim->status();
    v.sample = lane.sim->sample();
    lane.monitor->annotate(v.sample);
    MetricsAccumulator so_far = lane.metrics;
    if (lane.unmetered) so_far.add(*lane.sim, *lane.unmetered);
    v.metrics = so_far.result();
    v.steps = lane.sim->steps();
  }
  return views;
}

void SimRunner::publish(WallClock::time_point now) {
  auto s = std::make_shared<Snapshot>();
  const Lane& primary = lanes_.front();
  const Simulation& sim = *primary.sim;
  const Scenario& sc = sim.scenario();
  s->t = time();
  s->running = running_;
  s->speed = pacer_.max() ? 0.0 : pacer_.factor();
  s->max_speed = pacer_.max();
  s->scenario = sc.name;
  s->status = sim.status();
  s->sample = sim.sample();
  primary.monitor->annotate(s->sample);
  // The faults of a run that goes on: one that has ended took no commands since.
  for (const FaultSpec& f : lead().sim->faults()) s->faults.push_back({f, f.active_at(s->t), f.from > s->t && f.to > f.from, f.to <= f.from});
  s->controller = sim.controller();
  s->bounds = sim.bounds();
  s->motors = sc.train.motors;
  s->steps = sim.steps();
  s->output_every = sc.output_every;
  s->duration = sc.duration;
  s->modes = modes_;
  s->runs = run_views();

  s->realtime_factor = realtime_factor(s->t, now);

  std::lock_guard lk(mu_);
  s->version = ++snapshot_version_;
  stats_.realtime_factor = s->realtime_factor;
  snapshot_ = std::move(s);
}

CommandResult SimRunner::apply(Queued& q) {
  CommandResult r;
  r.seq = ++command_seq_;
  r.t = time();
  std::optional<Error> refused = std::visit(Overloaded{
                                                [&](Control& c) { return control(c); },
                                                [&](Speed& s) { return set_speed(s); },
                                                [&](LoadScenario& l) { return load(std::move(l)); },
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
      if (all_done()) {
        if (lanes_.size() > 1) return Error{ErrorKind::conflict, "action", "every compared run has ended; reset it first"};
        return Error{ErrorKind::conflict, "action",
                     std::string("the run has ") + (lanes_.front().sim->status().state == RunState::diverged ? "diverged" : "finished") +
                         "; reset it first"};
      }
      running_ = true;
      pacer_.anchor(time(), clock_.now());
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
  if (all_done()) return Error{ErrorKind::conflict, "action", "the run has ended; reset it first"};
  // A long step command is one command (nothing else applies before it ends), but readers
  // still see it progress: bursts of 20 ms, each followed by a publication.
  std::uint64_t n = 0;
  for (;;) {
    n += run_burst(steps - n, kInf, clock_.now() + std::chrono::milliseconds(20));
    if (n == steps || all_done()) break;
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
  pacer_.anchor(time(), clock_.now());
  rtf_window_.clear();
  RunnerEvent e;
  e.kind = "speed";
  e.text = s.max ? "speed max" : "speed " + fmt(s.factor) + "x";
  if (!s.max) e.speed = s.factor;
  add_event(std::move(e));
  return std::nullopt;
}

std::optional<Error> SimRunner::load(LoadScenario l) {
  const std::string name = l.scenario.name;
  {
    std::lock_guard lk(mu_);
    base_ = std::move(l.scenario);
    compare_ = std::move(l.compare);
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
  Lane& first = lead();
  auto* inj = std::get_if<InjectFault>(&c);
  if (inj && std::isnan(inj->fault.from)) inj->fault.from = time();
  if (const auto* update = std::get_if<GainUpdate>(&c); update && !compare_.empty()) {
    if (auto err = compared_gains(*update)) return err;
  } else {
    if (auto err = first.sim->apply(c)) return err;
    if (inj) {
      fault_id = first.sim->faults().back().id;
      inj->fault.id = fault_id;  // the same id in every run
    }
    // The runs that go on take it too: they share the faults, so what the first took they take
    // (a refusal here would be a refusal in the replay of that run as well: told as its event).
    for (Lane& lane : lanes_) {
      if (&lane == &first || lane.sim->done()) continue;
      Command copy = c;
      if (auto err = lane.sim->apply(copy)) {
        RunnerEvent e;
        e.kind = "command_error";
        e.text = lane.name + ": " + err->message;
        e.error = std::move(err);
        e.run = lane.name;
        add_event(std::move(e));
      }
    }
  }
  // Equivalent, and replayable: nothing changes before a fault starts.
  const double at = inj ? inj->fault.from : time();
  rerecord();
  std::lock_guard lk(mu_);
  log_.push_back({at, c});
  return std::nullopt;
}

std::optional<Error> SimRunner::compared_gains(const GainUpdate& update) {
  // Checked once against the ranges (the same for every kind), then each run that goes on takes
  // the part its law reads; the log keeps the whole update: a replayed run applying gains its
  // law does not read follows the same trajectory.
  ControllerSpec checked = lead().sim->controller();
  if (auto err = apply_gains(checked, update)) return err;
  std::vector<Lane*> takers;
  std::vector<GainUpdate> parts;
  for (Lane& lane : lanes_) {
    if (lane.sim->done()) continue;
    if (auto part = gains_used_by(lane.sim->controller().kind, update)) {
      takers.push_back(&lane);
      parts.push_back(std::move(*part));
    }
  }
  if (takers.empty()) {
    std::string field = "switching";
    for (const GainInfo& g : gain_table())
      if (update.*(g.update)) {
        field = g.name;
        break;
      }
    return Error{ErrorKind::invalid, field, "none of the compared controllers that are still running uses it"};
  }
  for (std::size_t i = 0; i < takers.size(); ++i) {
    Command part = parts[i];
    if (auto err = takers[i]->sim->apply(part)) return err;  // cannot happen: checked above
  }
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
    if (running_ && !all_done()) advance_paced(now);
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
    if (pacer_.resync_if_behind(time(), now)) {
      std::lock_guard lk(mu_);
      ++stats_.pacing_resyncs;
    }
    target = pacer_.target(now);
  }
  const std::uint64_t steps = run_burst(std::numeric_limits<std::uint64_t>::max(), target, now + opt_.burst);
  // Pacing error in wall milliseconds, after each burst that stepped: how far the run is from
  // where the clock now says it should be.
  if (!pacer_.max() && steps > 0) record_lag(std::abs(pacer_.target(clock_.now()) - time()) / pacer_.factor() * 1e3);
  flush_records();
  drain_engine_events();
  if (all_done()) running_ = false;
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
  if (!running_ || all_done()) {
    clock_.wait_until(lk, wake_, clock_.now() + std::chrono::milliseconds(50));
  } else if (!pacer_.max()) {
    // Sleep until the next step is due (at most 2 ms, so that snapshots stay fresh).
    const auto due = pacer_.due(time() + lead().sim->scenario().dt);
    clock_.wait_until(lk, wake_, std::min(due, clock_.now() + std::chrono::milliseconds(2)));
  }
  return true;
}

}  // namespace hstsim::runtime
