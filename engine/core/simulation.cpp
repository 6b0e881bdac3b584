#include "engine/core/simulation.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "engine/core/failure_projection.hpp"
#include "engine/core/gain_rules.hpp"
#include "engine/core/lyapunov_monitor.hpp"

namespace hstsim {

namespace {

double deg_to_rad(double deg) { return deg * std::numbers::pi / 180.0; }

std::string fmt_time(double t) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", t);
  return buf;
}

const char* fault_kind_name(FaultSpec::Kind k) {
  switch (k) {
    case FaultSpec::Kind::force: return "force";
    case FaultSpec::Kind::effectiveness: return "effectiveness";
    case FaultSpec::Kind::lock_in_place: return "lock-in-place";
  }
  return "?";
}

}  // namespace

Simulation::Simulation(Scenario scenario)
    : sc_(std::move(scenario)), reference_(sc_.reference), bounds_(design_bounds(sc_)), loop_(sc_, bounds_) {
  assert(validate(sc_).empty());
  // Two instants closer than this are one: far below dt, far above the rounding of t.
  tol_ = std::max(1e-9 * sc_.dt, 16.0 * sc_.duration * std::numeric_limits<double>::epsilon());

  for (FaultSpec& f : sc_.faults) f.id = take_fault_id(f.id, next_fault_id_);
  for (const ModeSpec& m : sc_.modes) mode_vartheta_.push_back(std::sin(deg_to_rad(m.theta_deg)));
  locked_value_.assign(sc_.faults.size(), 0.0);
  locked_captured_.assign(sc_.faults.size(), 0);
  fault_was_active_.assign(sc_.faults.size(), 0);

  // Every known switching instant.
  for (const ModeSpec& m : sc_.modes) {
    add_breakpoint(m.from);
    for (double r : m.ramp)
      if (r > 0) add_breakpoint(m.from + r);
  }
  for (const DisturbanceSpec& d : sc_.disturbance) {
    add_breakpoint(d.from);
    add_breakpoint(d.to);
  }
  for (const FaultSpec& f : sc_.faults) {
    add_breakpoint(f.from);
    add_breakpoint(f.to);
  }
  for (double t : reference_.breakpoints()) add_breakpoint(t);
  for (const ScheduledCommand& s : sc_.schedule) add_breakpoint(s.at);
  add_breakpoint(sc_.duration);

  y_.setZero();
  y_[StateLayout::x1] = sc_.initial.x;
  y_[StateLayout::x2] = sc_.initial.v;

  // A first segment with lock-in-place faults not yet captured (so that a lock at t = 0 captures
  // the command of the healthy configuration), then the estimates from the truth at t = 0.
  rebuild_segment();
  init_estimates();
  pack();
  evaluate_k1();
  process_boundary(true);
}

void Simulation::add_breakpoint(double t) {
  if (!std::isfinite(t) || t <= t_ + tol_ || t > sc_.duration + tol_) return;
  auto it = std::lower_bound(breakpoints_.begin() + bp_cursor_, breakpoints_.end(), t);
  if (it != breakpoints_.end() && *it == t) return;
  breakpoints_.insert(it, t);
}

void Simulation::emit(SimEvent::Kind kind, int id, std::string text) {
  events_.push_back({kind, t_, id, std::move(text)});
}

std::vector<SimEvent> Simulation::take_events() {
  std::vector<SimEvent> out;
  out.swap(events_);
  return out;
}

void Simulation::init_estimates() {
  const double ratio = sc_.initial.estimate_ratio;
  const ControllerSpec& c = sc_.controller;
  const int n = sc_.train.motors;
  // The command's effective gain at t = 0 (k_nu, or k_nu / n for the total-force law).
  const double g_u = c.failure_compensation ? seg_.k_cmd : seg_.k_cmd / n;
  est_.mode.clear();
  for (const ModeSpec& m : sc_.modes) {
    const double mass = m.mass > 0 ? m.mass : sc_.train.mass;
    ModeEstimates e;
    e.a = ratio * m.a;
    e.b = ratio * m.b;
    e.c = ratio * m.c;
    e.vartheta = ratio * std::sin(deg_to_rad(m.theta_deg));
    e.D = ratio * m.D;
    e.rho = ratio * mass / std::max(g_u, 1e-12);
    est_.mode.push_back(e);
  }
  est_.lambda.clear();
  for (const DisturbanceSpec& d : sc_.disturbance) {
    // The mass of the mode in which the piece starts.
    double mass = sc_.train.mass;
    for (const ModeSpec& m : sc_.modes)
      if (m.from <= d.from) mass = m.mass > 0 ? m.mass : sc_.train.mass;
    est_.lambda.push_back(ratio * d.signal.bound() / mass);
  }
  const int n_xi = xi_size(c);
  est_.xi.assign(n_xi, 0.0);
  if (seg_.xi_representable)
    for (int k = 0; k < n_xi && k < static_cast<int>(seg_.xi_true.size()); ++k) est_.xi[k] = ratio * seg_.xi_true[k];
  est_.rho_knu = c.failure_compensation ? ratio / std::max(seg_.k_cmd, 1e-12) : 0.0;
  est_.pid_integral = 0.0;
  est0_ = est_;
}

void Simulation::rebuild_segment() {
  const double te = t_ + tol_;  // the configuration for the interval that starts at t_
  const bool first = prev_mode_ < 0;
  // A lock-in-place fault freezes what its motor delivered just before: the previous segment's
  // output at t_ (the healthy command for the very first segment).
  bool capture = false;
  for (std::size_t i = 0; i < sc_.faults.size(); ++i) {
    const FaultSpec& f = sc_.faults[i];
    if (f.kind == FaultSpec::Kind::lock_in_place && !locked_captured_[i] && f.from <= te && te < f.to) capture = true;
  }
  double nu0_prev = 0.0;
  if (capture && !first) nu0_prev = loop_.command(t_, y_);
  const bool segment_exists = seg_.motor_fault.size() == static_cast<std::size_t>(sc_.train.motors);
  if (segment_exists) prev_seg_ = seg_;

  Segment& s = seg_;
  s.t_begin = t_;

  // Mode.
  std::size_t mi = 0;
  for (std::size_t i = 0; i < sc_.modes.size(); ++i)
    if (sc_.modes[i].from <= te) mi = i;
  const ModeSpec& mode = sc_.modes[mi];
  s.mode = static_cast<int>(mi);
  s.m = 1.0 / (mode.mass > 0 ? mode.mass : sc_.train.mass);
  s.a = mode.a;
  s.b = mode.b;
  s.c = mode.c;
  s.vartheta = std::sin(deg_to_rad(mode.theta_deg));
  s.D = mode.D;
  s.mode_from = mode.from;
  for (int k = 0; k < kRampedParams; ++k) {
    const double r = mode.ramp[k];
    s.ramp[k] = (r > 0 && te < mode.from + r) ? r : 0.0;
  }
  s.reference = reference_.piece_at(te);

  // Disturbance pieces.
  s.disturbance.clear();
  s.lambda_index.clear();
  s.lambda_known = 0.0;
  for (std::size_t j = 0; j < sc_.disturbance.size(); ++j) {
    const DisturbanceSpec& d = sc_.disturbance[j];
    if (!(d.from <= te && te < d.to)) continue;
    s.disturbance.push_back({&d.signal, d.from});
    s.lambda_index.push_back(static_cast<int>(j));
    if (d.bound) s.lambda_known += *d.bound * s.m;
  }

  // Actuators.
  const int n = sc_.train.motors;
  s.motor_fault.assign(n, -1);
  s.fault_forces.clear();
  s.locked_force = 0.0;
  double k_cmd = 0.0;
  for (std::size_t i = 0; i < sc_.faults.size(); ++i) {
    const FaultSpec& f = sc_.faults[i];
    if (!(f.from <= te && te < f.to)) continue;
    if (f.kind == FaultSpec::Kind::lock_in_place && !locked_captured_[i]) {
      if (first) continue;  // healthy until the first real segment captures it
      locked_value_[i] = segment_exists ? motor_force(prev_seg_, f.motor - 1, t_, nu0_prev) : 0.0;
      locked_captured_[i] = 1;
    }
    s.motor_fault[f.motor - 1] = static_cast<int>(i);
    const Signal* unparam = f.unparam.empty() ? nullptr : &f.unparam;
    switch (f.kind) {
      case FaultSpec::Kind::force: s.fault_forces.push_back({&f.force, unparam, f.from}); break;
      case FaultSpec::Kind::effectiveness:
        k_cmd += f.effectiveness;
        if (unparam) s.fault_forces.push_back({nullptr, unparam, f.from});
        break;
      case FaultSpec::Kind::lock_in_place:
        s.locked_force += locked_value_[i];
        if (unparam) s.fault_forces.push_back({nullptr, unparam, f.from});
        break;
    }
  }
  for (int j = 0; j < n; ++j)
    if (s.motor_fault[j] < 0) k_cmd += 1.0;
  s.k_cmd = k_cmd;

  // The failed force on the controller's basis, for the Lyapunov monitor.
  project_failed_force(sc_, s, t_, xi_size(sc_.controller));

  if (first) {
    prev_mode_ = s.mode;
    return;
  }
  // Events.
  if (s.mode != prev_mode_) {
    emit(SimEvent::Kind::mode, s.mode, "mode " + std::to_string(s.mode + 1) + " from t = " + fmt_time(mode.from) + " s");
    prev_mode_ = s.mode;
  }
  fault_was_active_.resize(sc_.faults.size(), 0);
  for (std::size_t i = 0; i < sc_.faults.size(); ++i) {
    const FaultSpec& f = sc_.faults[i];
    const bool active = s.motor_fault[f.motor - 1] == static_cast<int>(i);
    if (active && !fault_was_active_[i])
      emit(SimEvent::Kind::fault_start, f.id,
           "fault " + std::to_string(f.id) + " (" + fault_kind_name(f.kind) + ") on motor " + std::to_string(f.motor) + " starts");
    if (!active && fault_was_active_[i])
      emit(SimEvent::Kind::fault_end, f.id, "fault " + std::to_string(f.id) + " on motor " + std::to_string(f.motor) + " ends");
    fault_was_active_[i] = active;
  }
}

double Simulation::motor_force(const Segment& seg, int motor0, double t, double nu0) const {
  const int i = seg.motor_fault[motor0];
  if (i < 0) return loop_.clamp_command(nu0);
  const FaultSpec& f = sc_.faults[i];
  const double u = f.unparam.empty() ? 0.0 : f.unparam(t, f.from);
  switch (f.kind) {
    case FaultSpec::Kind::force: return f.force(t, f.from) + u;
    case FaultSpec::Kind::effectiveness: return f.effectiveness * loop_.clamp_command(nu0) + u;
    case FaultSpec::Kind::lock_in_place: return locked_value_[i] + u;
  }
  return 0.0;
}

StateVector Simulation::initial_compact(const StateLayout& L) const {
  StateVector v = StateVector::Zero();
  const ControllerSpec& c = sc_.controller;
  if (c.kind == ControllerKind::pid) return v;
  const ModeEstimates& m = est0_.mode[seg_.mode];
  v.segment(L.est, 6) << m.a, m.b, m.c, m.vartheta, m.D, m.rho;
  v[StateLayout::rho_knu] = est0_.rho_knu;
  for (int k = 0; k < L.n_xi; ++k) v[L.xi + k] = est0_.xi[k];
  for (int j = 0; j < L.n_lambda; ++j) v[L.lambda + j] = est0_.lambda[seg_.lambda_index[j]];
  return v;
}

void Simulation::pack() {
  const double x1 = y_[StateLayout::x1];
  const double x2 = y_[StateLayout::x2];
  const ControllerSpec& c = sc_.controller;
  StateLayout L;
  y_.setZero();
  if (c.kind == ControllerKind::pid) {
    L.size = 3;
    y_[StateLayout::pid_integral] = est_.pid_integral;
  } else {
    L.n_xi = xi_size(c);
    L.lambda = StateLayout::xi + L.n_xi;
    L.n_lambda = c.unknown_disturbance_bounds ? static_cast<int>(seg_.lambda_index.size()) : 0;
    L.size = L.lambda + L.n_lambda;
    assert(L.size <= kStateCapacity);
    const ModeEstimates& m = est_.mode[seg_.mode];
    y_.segment(L.est, 6) << m.a, m.b, m.c, m.vartheta, m.D, m.rho;
    y_[StateLayout::rho_knu] = est_.rho_knu;
    for (int k = 0; k < L.n_xi; ++k) y_[L.xi + k] = est_.xi[k];
    for (int j = 0; j < L.n_lambda; ++j) y_[L.lambda + j] = est_.lambda[seg_.lambda_index[j]];
  }
  y_[StateLayout::x1] = x1;
  y_[StateLayout::x2] = x2;
  // Entries past the layout's size must stay zero in every vector RK4 combines.
  k1_.setZero();
  scratch_.k2.setZero();
  scratch_.k3.setZero();
  scratch_.k4.setZero();
  scratch_.tmp.setZero();
  // theta(0) in the new layout, for sigma-modification.
  loop_.set_segment(&seg_, L, initial_compact(L), t_);
}

void Simulation::unpack_into(Estimates& e) const {
  const StateLayout& L = loop_.layout();
  const ControllerSpec& c = sc_.controller;
  if (L.size <= 2 && c.kind != ControllerKind::pid) return;  // nothing packed yet
  if (c.kind == ControllerKind::pid) {
    e.pid_integral = y_[StateLayout::pid_integral];
    return;
  }
  ModeEstimates& m = e.mode[seg_.mode];
  m.a = y_[L.est + 0];
  m.b = y_[L.est + 1];
  m.c = y_[L.est + 2];
  m.vartheta = y_[L.est + 3];
  m.D = y_[L.est + 4];
  m.rho = y_[L.est + 5];
  e.rho_knu = y_[StateLayout::rho_knu];
  for (int k = 0; k < L.n_xi; ++k) e.xi[k] = y_[L.xi + k];
  for (int j = 0; j < L.n_lambda; ++j) e.lambda[seg_.lambda_index[j]] = y_[L.lambda + j];
}

Estimates Simulation::estimates() const {
  Estimates e = est_;
  unpack_into(e);
  return e;
}

void Simulation::evaluate_k1() {
  loop_.eval(t_, y_, k1_, out_);
  update_point();
}

void Simulation::update_point() {
  const Exogenous& ex = loop_.exogenous(t_);
  point_.t = t_;
  point_.x = y_[StateLayout::x1];
  point_.v = y_[StateLayout::x2];
  point_.xm = ex.ref.x;
  point_.vm = ex.ref.v;
  point_.e = out_.z1;
  point_.ev = point_.v - ex.ref.v;
  point_.z2 = out_.z2;
  point_.F = out_.F;
  point_.nu0 = out_.nu0;
}

void Simulation::process_boundary(bool switching) {
  at_output_ = false;
  const double t_out = static_cast<double>(out_j_) * sc_.output_every;
  if (std::abs(t_ - t_out) <= tol_) {
    at_output_ = true;
    ++out_j_;
  }
  if (switching) {
    while (bp_cursor_ < breakpoints_.size() && breakpoints_[bp_cursor_] <= t_ + tol_) ++bp_cursor_;
    unpack_into(est_);
    rebuild_segment();
    pack();
    evaluate_k1();
  } else {
    update_point();  // k1 and its outputs came with the step
  }
  if (switching) {
    while (sched_cursor_ < sc_.schedule.size() && sc_.schedule[sched_cursor_].at <= t_ + tol_) {
      if (auto err = apply_now(sc_.schedule[sched_cursor_].command))
        emit(SimEvent::Kind::command_error, 0, to_string(under(index_path("schedule", sched_cursor_), std::move(*err))));
      ++sched_cursor_;
    }
  }
  check_divergence();
  if (status_.state == RunState::running && t_ >= sc_.duration - tol_) {
    status_ = {RunState::finished, t_, ""};
    emit(SimEvent::Kind::finished, 0, "finished at t = " + fmt_time(t_) + " s");
  }
}

void Simulation::check_divergence() {
  if (status_.state != RunState::running) return;
  std::string reason;
  // Every state entry feeds x2' and F within one evaluation, so a NaN or inf anywhere shows here.
  if (!std::isfinite(out_.F + y_[StateLayout::x1] + y_[StateLayout::x2] + k1_[StateLayout::x2]) ||
      !std::isfinite(out_.nu0)) {
    reason = "non-finite state or control";
  } else if (std::abs(point_.e) > sc_.limits.max_abs_e) {
    reason = "|e| = " + fmt_time(std::abs(point_.e)) + " m exceeds limits.max_abs_e";
  } else if (std::abs(point_.v) > sc_.limits.max_abs_v) {
    reason = "|v| = " + fmt_time(std::abs(point_.v)) + " m/s exceeds limits.max_abs_v";
  }
  if (reason.empty()) return;
  status_ = {RunState::diverged, t_, reason};
  emit(SimEvent::Kind::diverged, 0, "diverged at t = " + fmt_time(t_) + " s: " + reason);
}

void Simulation::step() {
  if (done()) return;
  const double t_grid = static_cast<double>(k_ + 1) * sc_.dt;
  const double t_bp = bp_cursor_ < breakpoints_.size() ? breakpoints_[bp_cursor_] : kInf;
  const double t_out = static_cast<double>(out_j_) * sc_.output_every;
  const double t_min = std::min({t_grid, t_bp, t_out});
  // Instants within tol of each other are one; a switching instant keeps its exact value.
  const bool hit_bp = t_bp <= t_min + tol_;
  const bool hit_grid = t_grid <= t_min + tol_;
  const double t_next = hit_bp ? t_bp : (hit_grid ? t_grid : t_out);
  if (hit_grid) ++k_;

  loop_.step(t_, t_next, hit_grid && k_ % SineBank::kResyncSteps == 0, y_, k1_, out_, scratch_);
  last_h_ = t_next - t_;
  t_ = t_next;
  ++steps_;

  if (const auto& p = sc_.controller.projection; p && sc_.controller.kind == ControllerKind::adaptive) {
    const StateLayout& L = loop_.layout();
    y_[L.est + 5] = std::clamp(y_[L.est + 5], p->rho_min, p->rho_max);
    y_[StateLayout::rho_knu] = std::clamp(y_[StateLayout::rho_knu], p->rho_knu_min, p->rho_knu_max);
  }
  process_boundary(hit_bp);
}

std::uint64_t Simulation::advance(std::uint64_t max_steps) {
  std::uint64_t n = 0;
  while (n < max_steps && !done()) {
    step();
    ++n;
  }
  return n;
}

std::optional<Error> Simulation::apply(const Command& command) {
  if (done()) return Error{ErrorKind::conflict, "", "the run has ended (" + std::string(status_.state == RunState::diverged ? "diverged" : "finished") + "); reset it first"};
  auto err = apply_now(command);
  if (!err) check_divergence();
  return err;
}

std::optional<Error> Simulation::apply_now(const Command& command) {
  const int n = sc_.train.motors;
  if (const auto* inj = std::get_if<InjectFault>(&command)) {
    FaultSpec f = inj->fault;
    if (f.motor < 1 || f.motor > n)
      return Error{ErrorKind::invalid, "motor", "motor " + std::to_string(f.motor) + " out of range 1.." + std::to_string(n)};
    if (!std::isfinite(f.from)) return Error{ErrorKind::invalid, "at", "must be a finite time"};
    if (f.from < t_ - tol_) return Error{ErrorKind::conflict, "at", "t = " + fmt_time(f.from) + " s is in the past (now " + fmt_time(t_) + " s)"};
    if (f.from < t_) f.from = t_;
    if (!(f.to > f.from)) return Error{ErrorKind::invalid, "until", "must be later than the start"};
    if (f.kind == FaultSpec::Kind::effectiveness && !(f.effectiveness >= 0.0 && f.effectiveness <= 1.0))
      return Error{ErrorKind::invalid, "effectiveness", "must be within [0, 1]"};
    if (!(f.unparam_bound >= 0.0 && std::isfinite(f.unparam_bound))) return Error{ErrorKind::invalid, "unparam_bound", "must be >= 0"};
    for (const FaultSpec& g : sc_.faults)
      if (g.motor == f.motor && g.from < f.to && f.from < g.to)
        return Error{ErrorKind::conflict, "motor", "motor " + std::to_string(f.motor) + " already has fault " + std::to_string(g.id) +
                                         " on [" + fmt_time(g.from) + ", " + (std::isinf(g.to) ? "end" : fmt_time(g.to)) +
                                         "); repair it first"};
    for (const FaultSpec& g : sc_.faults)
      if (f.id > 0 && g.id == f.id) return Error{ErrorKind::conflict, "id", "fault id " + std::to_string(f.id) + " is already in use"};
    f.id = take_fault_id(f.id, next_fault_id_);
    unpack_into(est_);
    sc_.faults.push_back(f);
    locked_value_.push_back(0.0);
    locked_captured_.push_back(0);
    fault_was_active_.push_back(0);
    add_breakpoint(f.from);
    add_breakpoint(f.to);
    emit(SimEvent::Kind::fault_injected, f.id,
         "fault " + std::to_string(f.id) + " (" + fault_kind_name(f.kind) + ") on motor " + std::to_string(f.motor) +
             " injected for t >= " + fmt_time(f.from) + " s");
  } else if (const auto* rep = std::get_if<RepairFault>(&command)) {
    auto it = std::find_if(sc_.faults.begin(), sc_.faults.end(), [&](const FaultSpec& f) { return f.id == rep->id; });
    if (it == sc_.faults.end()) return Error{ErrorKind::not_found, "id", "no fault with id " + std::to_string(rep->id)};
    if (it->to <= t_ + tol_ || it->to <= it->from)
      return Error{ErrorKind::conflict, "id", "fault " + std::to_string(rep->id) + " already ended or was cancelled"};
    unpack_into(est_);
    // Active: it ends now; pending: it never starts.
    it->to = std::max(it->from, t_);
    if (it->from > t_) it->to = it->from;
    emit(SimEvent::Kind::fault_repaired, it->id, "fault " + std::to_string(it->id) + " repaired");
  } else if (const auto* g = std::get_if<GainUpdate>(&command)) {
    ControllerSpec next = sc_.controller;
    if (auto err = apply_gains(next, *g)) return err;
    unpack_into(est_);
    sc_.controller = next;
    bounds_ = design_bounds(sc_);
    loop_.set_bounds(bounds_);
    emit(SimEvent::Kind::gains, 0, "gains changed");
  }
  rebuild_segment();
  pack();
  evaluate_k1();
  return std::nullopt;
}

Sample Simulation::sample() const {
  Sample s;
  s.p = point_;
  const Exogenous& ex = loop_.exogenous(t_);
  s.am = ex.ref.a;
  s.mode = seg_.mode;
  s.healthy_true = seg_.k_cmd;
  const Estimates e = estimates();
  const ControllerSpec& c = sc_.controller;
  s.healthy_est = c.failure_compensation && c.kind != ControllerKind::pid ? 1.0 / e.rho_knu : std::nan("");
  if (c.kind != ControllerKind::pid) s.est = e.mode[seg_.mode];
  const double g_u = c.failure_compensation ? seg_.k_cmd : seg_.k_cmd / sc_.train.motors;
  s.rho_true = 1.0 / (seg_.m * g_u);
  if (c.unknown_disturbance_bounds) {
    for (int j : seg_.lambda_index) s.lambda += e.lambda[j];
  } else {
    s.lambda = seg_.lambda_known;
  }
  s.xi = e.xi;
  if (seg_.xi_representable) s.xi_true = seg_.xi_true;
  s.v2 = lyapunov_v2(LyapunovInputs{sc_, seg_, e, point_.e, point_.z2});
  s.dbar = ex.dbar;
  s.motor_force.resize(sc_.train.motors);
  for (int j = 0; j < sc_.train.motors; ++j) s.motor_force[j] = motor_force(seg_, j, t_, point_.nu0);
  return s;
}

void Simulation::light_sample(LightSample& out) const {
  using L = LightSample;
  auto& c = out.c;
  const ControllerSpec& ctl = sc_.controller;
  c[L::t] = point_.t;
  c[L::x] = point_.x;
  c[L::v] = point_.v;
  c[L::xm] = point_.xm;
  c[L::vm] = point_.vm;
  c[L::e] = point_.e;
  c[L::ev] = point_.ev;
  c[L::F] = point_.F;
  c[L::nu0] = point_.nu0;
  c[L::z2] = point_.z2;
  const Exogenous& ex = loop_.exogenous(t_);  // cached by the step that led here
  c[L::am] = ex.ref.a;
  c[L::mode] = seg_.mode + 1;
  c[L::healthy] = seg_.k_cmd;
  scratch_est_ = est_;  // reuses the vectors' storage
  unpack_into(scratch_est_);
  const Estimates& e = scratch_est_;
  const bool law = ctl.kind != ControllerKind::pid;
  c[L::healthy_est] = law && ctl.failure_compensation ? 1.0 / e.rho_knu : std::nan("");
  c[L::rho_h] = law ? e.mode[seg_.mode].rho : std::nan("");
  const double g_u = ctl.failure_compensation ? seg_.k_cmd : seg_.k_cmd / sc_.train.motors;
  c[L::rho_true] = 1.0 / (seg_.m * g_u);
  double lambda = seg_.lambda_known;
  if (ctl.unknown_disturbance_bounds) {
    lambda = 0.0;
    for (int j : seg_.lambda_index) lambda += e.lambda[j];
  }
  c[L::lambda] = lambda;
  c[L::v2] = lyapunov_v2(LyapunovInputs{sc_, seg_, e, point_.e, point_.z2, mode_vartheta_.data()});
  c[L::dbar] = ex.dbar;
  for (int k = 0; k < L::kMaxXi; ++k) c[L::xi0 + k] = k < static_cast<int>(e.xi.size()) ? e.xi[k] : std::nan("");
}

const char* LightSample::name(int channel) {
  static const char* names[kChannels] = {"t",   "x",     "v",           "xm",    "vm",       "e",      "ev",
                                         "F",   "nu0",   "z2",          "am",    "mode",     "healthy", "healthy_est",
                                         "rho_h", "rho_true", "lambda", "V2", "dbar",     "xi0",    "xi1",
                                         "xi2", "xi3",   "xi4",         "xi5",   "xi6"};
  static_assert(kChannels == 26, "one name per channel");
  return channel >= 0 && channel < kChannels ? names[channel] : "?";
}

}  // namespace hstsim
