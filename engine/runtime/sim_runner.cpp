#include "engine/runtime/sim_runner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>

#include <stdexcept>

namespace hstsim::runtime {

namespace {

using Clock = WallClock;

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

RunnerEvent control_event(Control::Action action, std::string text) {
  RunnerEvent e;
  e.kind = kControlEvent;
  e.action = Control::kActions.name_of(action);
  e.text = std::move(text);
  return e;
}

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

constexpr std::size_t kLagSamples = 20000;
constexpr auto kPublishEvery = std::chrono::milliseconds(20);  // 50 Hz while running

std::unique_ptr<SimScheduler> own_scheduler(const RunnerOptions& o) {
  if (o.scheduler) {
    if (o.clock && o.clock != &o.scheduler->clock())
      throw std::invalid_argument("a runner's clock must be its scheduler's: the scheduler waits on it");
    return nullptr;
  }
  return std::make_unique<SimScheduler>(1, o.clock ? *o.clock : WallClock::steady());
}

}  // namespace

SimRunner::SimRunner(LoadScenario initial, RunnerOptions options)
    : opt_(options),
      own_scheduler_(own_scheduler(options)),
      scheduler_(options.scheduler ? *options.scheduler : *own_scheduler_),
      clock_(scheduler_.clock()),
      events_(options.event_capacity),
      recorder_(options.history),
      stepper_(describe_session(std::move(initial), ++epoch_), &recorder_) {
  lag_samples_.reserve(kLagSamples);
  drain_events();
  last_publish_ = clock_.now();
  publish(last_publish_);
  scheduler_.add(*this);
}

SimRunner::~SimRunner() { stop(); }

void SimRunner::stop() {
  {
    std::lock_guard lk(mu_);
    stop_ = true;
  }
  scheduler_.remove(*this);
  // Unanswered commands are dropped now, while whatever their completions hold is still alive
  // (no slice runs any more: the step in progress is this thread's to drop).
  stepping_.reset();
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
  scheduler_.wake(*this);
  return true;
}

std::shared_ptr<const Snapshot> SimRunner::latest() const {
  std::lock_guard lk(mu_);
  return snapshot_;
}

RunnerStats SimRunner::stats() const {
  RunnerStats s;
  std::vector<double> lags;
  {
    std::lock_guard lk(mu_);
    s = stats_;
    lags = lag_samples_;
  }
  // Worked out when asked (a scrape), not at every publication: with many sessions, 50 copies
  // and selections of 20,000 lags a second each were a fifth of the server's time.
  if (!lags.empty()) {
    const std::size_t k = static_cast<std::size_t>(0.99 * static_cast<double>(lags.size() - 1));
    std::nth_element(lags.begin(), lags.begin() + static_cast<std::ptrdiff_t>(k), lags.end());
    s.pacing_p99_ms = lags[k];
  }
  s.history_bytes = recorder_.memory_bytes();
  return s;
}

void SimRunner::drain_events() {
  stepper_.take_events(drained_);
  events_.add(drained_);
}

void SimRunner::add_event(RunnerEvent e) {
  e.t = stepper_.time();
  events_.add(std::move(e));
}

std::uint64_t SimRunner::run_burst(std::uint64_t max_steps, double target, Clock::time_point deadline) {
  std::uint64_t n = 0;
  while (n < max_steps && !stepper_.all_done() && stepper_.time() < target) {
    stepper_.step_round();
    if ((++n & 63) == 0 && clock_.now() >= deadline) break;
  }
  std::lock_guard lk(mu_);
  stats_.steps += n;
  return n;
}

WallClock::time_point SimRunner::open_burst_end(WallClock::time_point now) const {
  return std::min(now + opt_.burst, yield_by_);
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
  const Simulation& sim = stepper_.sim(0);
  const Scenario& sc = sim.scenario();
  s->t = stepper_.time();
  s->running = running_;
  s->speed = pacer_.max() ? 0.0 : pacer_.factor();
  s->max_speed = pacer_.max();
  s->scenario = sc.name;
  // Run 0's view is the session's display: taken once, with its V2 annotated once.
  s->runs = stepper_.run_views();
  s->status = s->runs[0].status;
  s->sample = s->runs[0].sample;
  // The faults of a run that goes on: one that has ended took no commands since.
  for (const FaultSpec& f : stepper_.sim(stepper_.lead()).faults())
    s->faults.push_back({f, f.active_at(s->t), f.from > s->t && f.to > f.from, f.to <= f.from});
  s->controller = s->runs[0].controller;
  s->bounds = sim.bounds();
  s->motors = sc.train.motors;
  s->steps = s->runs[0].steps;
  s->output_every = sc.output_every;
  s->duration = sc.duration;
  s->session = stepper_.info();
  s->modes = std::shared_ptr<const std::vector<ModeView>>(s->session, &s->session->modes);

  s->realtime_factor = realtime_factor(s->t, now);

  {
    std::lock_guard lk(mu_);
    s->version = ++snapshot_version_;
  }
  {
    std::lock_guard hk(hook_mu_);
    if (hook_) hook_(s);
  }
  std::lock_guard lk(mu_);
  stats_.realtime_factor = s->realtime_factor;
  snapshot_ = std::move(s);
}

void SimRunner::on_publish(PublishHook hook) {
  std::lock_guard hk(hook_mu_);
  hook_ = std::move(hook);
}

CommandResult SimRunner::apply(Queued& q) {
  CommandResult r;
  r.seq = ++command_seq_;
  r.t = stepper_.time();
  std::optional<Error> refused = std::visit(Overloaded{
                                                [&](Control& c) { return control(c); },
                                                [&](Speed& s) { return set_speed(s); },
                                                [&](LoadScenario& l) { return load(std::move(l)); },
                                                [&](Command& c) { return stepper_.apply(c, r.fault_id); },
                                            },
                                            q.command);
  if (refused) {
    r.ok = false;
    r.error = std::move(*refused);
  }
  // A step that ended in its first burst is answered as any command.
  if (stepping_ && step_ended()) stepping_.reset();
  {
    std::lock_guard lk(mu_);
    ++stats_.commands;
    if (!r.ok) ++stats_.commands_refused;
  }
  recorder_.flush();
  drain_events();
  return r;
}

std::optional<Error> SimRunner::control(const Control& c) {
  switch (c.action) {
    case Control::Action::start:
      if (stepper_.all_done()) {
        if (stepper_.size() > 1) return Error{ErrorKind::conflict, "action", "every compared run has ended; reset it first"};
        return Error{ErrorKind::conflict, "action",
                     std::string("the run has ") + (stepper_.sim(0).status().state == RunState::diverged ? "diverged" : "finished") +
                         "; reset it first"};
      }
      running_ = true;
      pacer_.anchor(stepper_.time(), clock_.now());
      rtf_window_.clear();
      add_event(control_event(Control::Action::start, "started"));
      return std::nullopt;
    case Control::Action::pause:
      running_ = false;
      add_event(control_event(Control::Action::pause, "paused"));
      return std::nullopt;
    case Control::Action::step:
      return start_step(c.steps);
    case Control::Action::reset:
      stepper_.reset();
      running_ = false;
      drain_events();
      add_event(control_event(Control::Action::reset, "reset"));
      return std::nullopt;
  }
  return std::nullopt;
}

std::optional<Error> SimRunner::start_step(std::uint64_t steps) {
  running_ = false;
  if (stepper_.all_done()) return Error{ErrorKind::conflict, "action", "the run has ended; reset it first"};
  stepping_ = Stepping{steps, 0, {}, {}};
  continue_step();
  return std::nullopt;
}

void SimRunner::continue_step() {
  Stepping& s = *stepping_;
  s.taken += run_burst(s.steps - s.taken, kInf, open_burst_end(clock_.now()));
  if (step_ended()) {
    drain_events();  // what the runs met on the way goes in the log before the step's own event
    RunnerEvent stepped = control_event(Control::Action::step, "stepped " + std::to_string(s.taken) + (s.taken == 1 ? " step" : " steps"));
    stepped.steps = s.taken;
    add_event(std::move(stepped));
    return;
  }
  // Readers see a long step progress.
  recorder_.flush();
  drain_events();
  publish_if_due(clock_.now(), false);
}

bool SimRunner::step_ended() const { return stepping_->taken == stepping_->steps || stepper_.all_done(); }

void SimRunner::finish_step() {
  Stepping s = std::move(*stepping_);
  stepping_.reset();
  recorder_.flush();
  drain_events();
  last_publish_ = clock_.now();
  publish(last_publish_);
  if (s.done) s.done(s.result);
}

std::optional<Error> SimRunner::set_speed(const Speed& s) {
  pacer_.set_speed(s.factor, s.max);
  pacer_.anchor(stepper_.time(), clock_.now());
  rtf_window_.clear();
  RunnerEvent e;
  e.kind = kSpeedEvent;
  e.text = s.max ? "speed max" : "speed " + fmt(s.factor) + "x";
  if (!s.max) e.speed = s.factor;
  add_event(std::move(e));
  return std::nullopt;
}

std::optional<Error> SimRunner::load(LoadScenario l) {
  const std::string name = l.scenario.name;
  stepper_.load(describe_session(std::move(l), ++epoch_));
  running_ = false;
  drain_events();
  RunnerEvent e;
  e.kind = kScenarioEvent;
  e.text = "loaded " + name;
  e.scenario = name;
  add_event(std::move(e));
  return std::nullopt;
}

SimScheduler::Next SimRunner::run_slice(WallClock::time_point yield_by) {
  yield_by_ = yield_by;
  if (stepping_) {
    {
      std::lock_guard lk(mu_);
      if (stop_) return SimScheduler::Next::when_woken();
    }
    continue_step();
    // The rest of a long step competes as max-speed work does: the paced sessions go first.
    if (!step_ended()) return SimScheduler::Next::max_speed();
    finish_step();
  }
  if (!apply_queued()) return SimScheduler::Next::when_woken();
  if (stepping_) return SimScheduler::Next::max_speed();
  // One reading of the clock for the slice: the burst's target and the snapshot that shows it
  // agree on what "now" is, even when the clock moves in between.
  const auto now = clock_.now();
  const bool was_running = running_;
  if (running_ && !stepper_.all_done()) advance_paced(now);
  publish_if_due(now, was_running && !running_);
  return next_slice(now);
}

SimScheduler::Next SimRunner::next_slice(WallClock::time_point now) const {
  // Paused or ended: nothing until a command (submit wakes the runner).
  if (!running_ || stepper_.all_done()) return SimScheduler::Next::when_woken();
  if (pacer_.max()) return SimScheduler::Next::max_speed();
  // When the next step is due, or the next snapshot (so that a slow run's snapshots, and its
  // real-time factor, stay fresh), but not sooner than pace_interval.
  const auto step_due = pacer_.due(stepper_.time() + stepper_.sim(stepper_.lead()).scenario().dt);
  const auto due = std::min(step_due, last_publish_ + kPublishEvery);
  return SimScheduler::Next::at_time(std::max(due, now + std::chrono::duration_cast<WallClock::duration>(opt_.pace_interval)));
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
  std::size_t applied = 0;
  while (applied < batch.size() && !stepping_) results.push_back(apply(batch[applied++]));
  if (stepping_) {
    // A step command goes on in the slices that follow: it is answered when it ends, and what was
    // queued after it waits for it, in its order.
    stepping_->result = results.back();
    stepping_->done = std::move(batch[applied - 1].done);
    results.pop_back();
    std::lock_guard lk(mu_);
    queue_.insert(queue_.begin(), std::make_move_iterator(batch.begin() + static_cast<std::ptrdiff_t>(applied)),
                  std::make_move_iterator(batch.end()));
  }
  // Answer after publishing, so that a client reading the state after its answer sees it.
  last_publish_ = clock_.now();
  publish(last_publish_);
  for (std::size_t i = 0; i < results.size(); ++i)
    if (batch[i].done) batch[i].done(results[i]);
  return true;
}

void SimRunner::advance_paced(WallClock::time_point now) {
  double target = kInf;
  if (!pacer_.max()) {
    if (pacer_.resync_if_behind(stepper_.time(), now)) {
      std::lock_guard lk(mu_);
      ++stats_.pacing_resyncs;
    }
    target = pacer_.target(now);
  }
  // A paced burst ends at its target; it is bounded by a burst only to catch up in turns.
  const auto deadline = pacer_.max() ? open_burst_end(now) : now + opt_.burst;
  const std::uint64_t steps = run_burst(std::numeric_limits<std::uint64_t>::max(), target, deadline);
  // Pacing error in wall milliseconds, after each burst that stepped: how far the run is from
  // where the clock now says it should be.
  if (!pacer_.max() && steps > 0) record_lag(std::abs(pacer_.target(clock_.now()) - stepper_.time()) / pacer_.factor() * 1e3);
  recorder_.flush();
  drain_events();
  if (stepper_.all_done()) running_ = false;
}

void SimRunner::record_lag(double lag_ms) {
  std::lock_guard lk(mu_);
  if (lag_samples_.size() < kLagSamples) {
    lag_samples_.push_back(lag_ms);
  } else {
    lag_samples_[lag_next_] = lag_ms;
    lag_next_ = (lag_next_ + 1) % kLagSamples;
  }
}

void SimRunner::publish_if_due(WallClock::time_point now, bool stopped) {
  // Fresh snapshots at 50 Hz while running, and one more when the run stops by itself.
  if (!((running_ || stepping_) && now - last_publish_ >= kPublishEvery) && !stopped) return;
  last_publish_ = now;
  publish(now);
}

}  // namespace hstsim::runtime
