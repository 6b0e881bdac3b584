#include "engine/runtime/session_stepper.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <variant>

#include "engine/core/gain_rules.hpp"
#include "engine/core/mode_label.hpp"

namespace hstsim::runtime {

namespace {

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

}  // namespace

SessionStepper::SessionStepper(std::shared_ptr<const SessionInfo> info, StepObserver* observer) : observer_(observer) {
  load(std::move(info));
}

void SessionStepper::load(std::shared_ptr<const SessionInfo> info) {
  info_ = std::move(info);
  log_.clear();
  own_events_.clear();
  runs_.clear();
  for (std::size_t k = 0; k < info_->size(); ++k) {
    Run& run = runs_.emplace_back();
    run.sim = std::make_unique<Simulation>(info_->run_scenario(k));
    run.monitor = std::make_unique<LyapunovMonitor>(*run.sim);
    run.unmetered = 0.0;
  }
  if (observer_) observer_->on_start(*this);
}

std::size_t SessionStepper::lead() const {
  for (std::size_t k = 0; k < runs_.size(); ++k)
    if (!runs_[k].sim->done()) return k;
  return 0;
}

double SessionStepper::time() const {
  double t = runs_.front().sim->time();
  for (const Run& run : runs_) t = std::max(t, run.sim->time());
  return t;
}

bool SessionStepper::all_done() const {
  return std::all_of(runs_.begin(), runs_.end(), [](const Run& r) { return r.sim->done(); });
}

void SessionStepper::step(Run& run) {
  if (run.unmetered) run.metrics.add(*run.sim, *run.unmetered);
  run.sim->step();
  run.unmetered = run.sim->last_step();
}

void SessionStepper::step_round() {
  const std::size_t first = lead();
  step(runs_[first]);
  if (observer_) observer_->on_point(*this, first);
  const double t = runs_[first].sim->time();
  // The others catch up: equal grids put them at the same time, except around a mode by
  // position, where a run's extra step to its crossing may put it a step ahead for a round.
  for (std::size_t k = 0; k < runs_.size(); ++k) {
    if (k == first) continue;
    Run& run = runs_[k];
    while (!run.sim->done() && run.sim->time() < t - 1e-9 * run.sim->scenario().dt) {
      step(run);
      if (observer_) observer_->on_point(*this, k);
    }
  }
  if (observer_) observer_->on_round(*this, first);
}

std::optional<Error> SessionStepper::apply(Command& c, int& fault_id) {
  Run& first = runs_[lead()];
  auto* inj = std::get_if<InjectFault>(&c);
  if (inj && std::isnan(inj->fault.from)) inj->fault.from = time();
  if (const auto* update = std::get_if<GainUpdate>(&c); update && info_->compared()) {
    if (auto err = compared_gains(*update)) return err;
  } else {
    if (auto err = first.sim->apply(c)) return err;
    if (inj) {
      fault_id = first.sim->faults().back().id;
      inj->fault.id = fault_id;  // the same id in every run
    }
    // The runs that go on take it too: they share the faults, so what the first took they take
    // (a refusal here would be a refusal in the replay of that run as well: told as its event).
    for (std::size_t k = 0; k < runs_.size(); ++k) {
      Run& run = runs_[k];
      if (&run == &first || run.sim->done()) continue;
      Command copy = c;
      if (auto err = run.sim->apply(copy)) {
        RunnerEvent e;
        e.t = time();
        e.kind = kSimEventKinds.name_of(SimEvent::Kind::command_error);
        e.text = info_->name(k) + ": " + err->message;
        e.error = std::move(err);
        e.run = info_->name(k);
        own_events_.push_back(std::move(e));
      }
    }
  }
  // Equivalent, and replayable: nothing changes before a fault starts.
  log_.push_back({inj ? inj->fault.from : time(), c});
  if (observer_) observer_->on_command(*this, log_.back());
  return std::nullopt;
}

std::optional<Error> SessionStepper::compared_gains(const GainUpdate& update) {
  // Checked once against the ranges (the same for every kind), then each run that goes on takes
  // the part its law reads; the log keeps the whole update: a replayed run applying gains its
  // law does not read follows the same trajectory.
  // A plugin law's parameters are its own: each run that declares one checks it.
  GainUpdate shared = update;
  shared.plugin.clear();
  ControllerSpec checked = runs_[lead()].sim->controller();
  if (auto err = apply_gains(checked, shared)) return err;
  std::vector<Run*> takers;
  std::vector<GainUpdate> parts;
  std::set<std::string> taken;
  for (Run& run : runs_) {
    if (run.sim->done()) continue;
    if (auto part = gains_used_by(run.sim->controller(), update)) {
      ControllerSpec own = run.sim->controller();
      if (auto err = apply_gains(own, *part)) return err;
      for (const auto& [flat, v] : part->plugin) taken.insert(flat);
      takers.push_back(&run);
      parts.push_back(std::move(*part));
    }
  }
  for (const auto& [flat, v] : update.plugin)
    if (!taken.count(flat)) return Error{ErrorKind::invalid, flat, "no compared plugin law that is still running declares it"};
  if (takers.empty()) {
    std::string field = "switching";
    for (const GainInfo& g : gain_table())
      if (update.*(g.update)) {
        field = g.name;
        break;
      }
    return Error{ErrorKind::invalid, field, "none of the compared controllers that are still running uses it"};
  }
  // Checked above; only a plugin's set_param can still refuse, so every law is offered its
  // parameters before any run changes, and a refusal hands the others theirs back.
  std::vector<PluginParamsOffer> offers;
  for (std::size_t i = 0; i < takers.size(); ++i) {
    auto offer = takers[i]->sim->offer_plugin_params(parts[i]);
    if (auto* err = std::get_if<Error>(&offer)) {
      for (std::size_t j = 0; j < i; ++j) takers[j]->sim->withdraw_plugin_params(offers[j]);
      return *err;
    }
    offers.push_back(std::get<PluginParamsOffer>(std::move(offer)));
  }
  for (std::size_t i = 0; i < takers.size(); ++i)
    if (auto err = takers[i]->sim->apply(offers[i])) return err;
  return std::nullopt;
}

void SessionStepper::take_events(std::vector<RunnerEvent>& out) {
  std::move(own_events_.begin(), own_events_.end(), std::back_inserter(out));
  own_events_.clear();
  for (std::size_t k = 0; k < runs_.size(); ++k) take_events(k, out);
}

bool SessionStepper::tells_shared(std::size_t k, double t) const {
  for (std::size_t j = 0; j < k; ++j)
    if (!runs_[j].sim->done() || runs_[j].sim->status().t >= t) return false;
  return true;
}

void SessionStepper::take_events(std::size_t k, std::vector<RunnerEvent>& out) {
  Simulation& sim = *runs_[k].sim;
  for (SimEvent& e : sim.take_events()) {
    const bool own = info_->compared() && own_event(e, sim.scenario());
    if (!own && !tells_shared(k, e.t)) continue;
    RunnerEvent& r = out.emplace_back();
    if (own) r.run = info_->name(k);
    r.t = e.t;
    r.kind = kSimEventKinds.name_of(e.kind);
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
  }
}

RunMetrics SessionStepper::metrics(std::size_t k) const {
  const Run& run = runs_[k];
  MetricsAccumulator so_far = run.metrics;
  if (run.unmetered) so_far.add(*run.sim, *run.unmetered);
  return so_far.result();
}

std::vector<RunView> SessionStepper::run_views() const {
  std::vector<RunView> views;
  views.reserve(runs_.size());
  for (std::size_t k = 0; k < runs_.size(); ++k) {
    const Run& run = runs_[k];
    RunView& v = views.emplace_back();
    v.name = info_->name(k);
    v.controller = run.sim->controller();
    v.status = run.sim->status();
    v.sample = run.sim->sample();
    run.monitor->annotate(v.sample);
    v.metrics = metrics(k);
    v.steps = run.sim->steps();
  }
  return views;
}

}  // namespace hstsim::runtime
