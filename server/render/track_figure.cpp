#include "server/render/track_figure.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <stdexcept>

#include "engine/core/mode_label.hpp"
#include "engine/core/mode_regions.hpp"

namespace hstsim::render {

namespace {

/// The window's index range [first, last) of t, widened by one sample on each side.
std::pair<std::size_t, std::size_t> window(const std::vector<double>& t, double from, double to) {
  std::size_t a = static_cast<std::size_t>(std::lower_bound(t.begin(), t.end(), from) - t.begin());
  std::size_t b = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), to) - t.begin());
  if (a > 0) --a;
  if (b < t.size()) ++b;
  return {a, b};
}

Series make_series(std::string label, const std::vector<double>& t, const std::vector<double>& v,
                   std::pair<std::size_t, std::size_t> w, double scale, int color, bool dashed) {
  Series s;
  s.label = std::move(label);
  s.color = color;
  s.dashed = dashed;
  if (v.size() != t.size()) return s;  // not recorded
  const auto a = static_cast<std::ptrdiff_t>(w.first), b = static_cast<std::ptrdiff_t>(w.second);
  s.t.assign(t.begin() + a, t.begin() + b);
  s.v.reserve(s.t.size());
  std::transform(v.begin() + a, v.begin() + b, std::back_inserter(s.v), [scale](double y) { return y * scale; });
  return s;
}

std::string format_force(double newton) {
  char buf[48];
  if (std::abs(newton) >= 1e3)
    std::snprintf(buf, sizeof buf, "%g kN", newton / 1e3);
  else
    std::snprintf(buf, sizeof buf, "%g N", newton);
  return buf;
}

std::string fault_label(const FaultSpec& f) {
  const std::string motor = "motor " + std::to_string(f.motor) + ": ";
  switch (f.kind) {
    case FaultSpec::Kind::effectiveness: {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%g %% effective", f.effectiveness * 100.0);
      return motor + buf;
    }
    case FaultSpec::Kind::lock_in_place: return motor + "locked in place";
    case FaultSpec::Kind::force: break;
  }
  const bool constant = std::all_of(f.force.terms.begin(), f.force.terms.end(),
                                    [](const SignalTerm& t) { return t.kind == SignalTerm::Kind::constant; });
  if (!constant) return motor + "time-varying force";
  const double v = f.force(0.0, 0.0);
  return v == 0.0 ? motor + "dead (0 N)" : motor + "stuck at " + format_force(v);
}

}  // namespace

TrackColumnSet track_panel_columns(const std::vector<TrackPanel>& panels) {
  TrackColumnSet c;
  for (TrackPanel p : panels) {
    switch (p) {
      case TrackPanel::distance: c.x = c.xm = true; break;
      case TrackPanel::error: c.e = true; break;
      case TrackPanel::speed_error: c.ev = true; break;
      case TrackPanel::force: c.F = c.nu0 = true; break;
      case TrackPanel::healthy: c.health = true; break;
    }
  }
  return c;
}

void RunTrack::reserve(std::size_t n, const TrackColumnSet& w) {
  t.reserve(n);
  const std::pair<bool, std::vector<double>*> cols[] = {{w.x, &x},   {w.xm, &xm},   {w.e, &e},
                                                        {w.ev, &ev}, {w.F, &F},     {w.nu0, &nu0},
                                                        {w.health, &healthy_true}, {w.health, &healthy_est}};
  for (const auto& [on, col] : cols)
    if (on) col->reserve(n);
}

void RunTrack::append(const StepPoint& p, const TrackColumnSet& w, double healthy_true_motors,
                          double healthy_est_motors) {
  t.push_back(p.t);
  if (w.x) x.push_back(p.x);
  if (w.xm) xm.push_back(p.xm);
  if (w.e) e.push_back(p.e);
  if (w.ev) ev.push_back(p.ev);
  if (w.F) F.push_back(p.F);
  if (w.nu0) nu0.push_back(p.nu0);
  if (w.health) {
    healthy_true.push_back(healthy_true_motors);
    healthy_est.push_back(healthy_est_motors);
  }
}

namespace {

/// "pid (diverged at 12.3 s)": a run's entry in a comparison's legend.
LegendEntry legend_entry(const RunTrack& r, std::size_t i) {
  std::string label = r.name;
  if (std::isfinite(r.diverged_at)) {
    char buf[64];
    std::snprintf(buf, sizeof buf, " (diverged at %.1f s)", r.diverged_at);
    label += buf;
  }
  return LegendEntry{label, compared_run_color(i), false};
}

/// The line's profile with the train where run 0's last recorded x at or before `to` puts it.
LineProfile profile_at(const LineProfile& profile, const RunTrack& r, double to) {
  LineProfile p = profile;
  const auto end = std::upper_bound(r.t.begin(), r.t.end(), to) - r.t.begin();
  for (auto k = end; k > 0 && r.x.size() == r.t.size(); --k)
    if (std::isfinite(r.x[static_cast<std::size_t>(k - 1)])) {
      p.train_km = r.x[static_cast<std::size_t>(k - 1)] * 1e-3;
      break;
    }
  return p;
}

}  // namespace

Figure build_track_figure(const SessionTrack& session, const std::vector<TrackPanel>& panels, double from, double to) {
  if (!(to > from) || !std::isfinite(from) || !std::isfinite(to))
    throw std::invalid_argument("the time window [" + std::to_string(from) + ", " + std::to_string(to) + "] is empty");
  if (session.runs.empty()) throw std::invalid_argument("a session track needs at least one run");
  const RunTrack& c = session.runs.front();
  Figure f;
  f.title = session.title;
  f.t0 = from;
  f.t1 = to;
  f.intervals = session.intervals;
  const auto w = window(c.t, from, to);
  if (session.profile) f.profile = profile_at(*session.profile, c, to);
  // Only the error, speed_error and force panels draw every run: without one of them the figure
  // is run 0's alone (no legend naming runs that are not drawn).
  const bool comparing = session.runs.size() > 1 && std::any_of(panels.begin(), panels.end(), [](TrackPanel p) {
    return p == TrackPanel::error || p == TrackPanel::speed_error || p == TrackPanel::force;
  });
  // The panels that draw every run: one series per run in the run's colour (the legend names
  // them, so the series carry no label of their own).
  auto every_run = [&](Panel& panel, std::vector<double> RunTrack::*column, double scale) {
    for (std::size_t i = 0; i < session.runs.size(); ++i) {
      const RunTrack& r = session.runs[i];
      panel.series.push_back(make_series("", r.t, r.*column, window(r.t, from, to), scale, compared_run_color(i), false));
    }
  };
  if (comparing)
    for (std::size_t i = 0; i < session.runs.size(); ++i) f.legend.push_back(legend_entry(session.runs[i], i));
  const std::string first = comparing ? " (" + c.name + ")" : "";
  for (TrackPanel p : panels) {
    Panel panel;
    switch (p) {
      case TrackPanel::distance:
        panel.title = "position" + first;
        panel.y_label = "x [km]";
        panel.series.push_back(make_series("x (train)", c.t, c.x, w, 1e-3, 0, false));
        panel.series.push_back(make_series("xₘ (reference)", c.t, c.xm, w, 1e-3, 1, true));
        break;
      case TrackPanel::error:
        panel.title = "position tracking error";
        panel.y_label = "e [m]";
        if (comparing) every_run(panel, &RunTrack::e, 1.0);
        else panel.series.push_back(make_series("e = x − xₘ", c.t, c.e, w, 1.0, 0, false));
        break;
      case TrackPanel::speed_error:
        panel.title = "speed tracking error";
        panel.y_label = "eᵥ [m/s]";
        if (comparing) every_run(panel, &RunTrack::ev, 1.0);
        else panel.series.push_back(make_series("eᵥ = v − vₘ", c.t, c.ev, w, 1.0, 0, false));
        break;
      case TrackPanel::force:
        panel.title = "traction force";
        panel.y_label = "F [kN]";
        if (comparing) {
          panel.title = "traction force F (all motors, delivered)";
          every_run(panel, &RunTrack::F, 1e-3);
          break;
        }
        panel.series.push_back(make_series("F (all motors, delivered)", c.t, c.F, w, 1e-3, 0, false));
        panel.series.push_back(make_series("ν₀ (command per motor)", c.t, c.nu0, w, 1e-3, 1, false));
        break;
      case TrackPanel::healthy:
        panel.title = "healthy motors" + first;
        panel.y_label = "kν [motors]";
        panel.series.push_back(make_series("kν (true)", c.t, c.healthy_true, w, 1.0, 2, false));
        panel.series.push_back(make_series("k̂ν = 1/ρ̂ (estimate)", c.t, c.healthy_est, w, 1.0, 3, true));
        break;
    }
    f.panels.push_back(std::move(panel));
  }
  const std::size_t drawn = comparing ? session.runs.size() : 1;
  for (std::size_t i = 0; i < drawn; ++i) {
    const RunTrack& r = session.runs[i];
    for (const RunTrack::Diagnostic& d : r.diagnostics) {
      Panel panel;
      panel.title = "diag_" + d.name + " (" + (comparing ? r.name + ", " : "") + "the law's diagnostic channel)";
      panel.y_label = d.name;
      panel.series.push_back(make_series("", r.t, d.v, window(r.t, from, to), 1.0, compared_run_color(i), false));
      f.panels.push_back(std::move(panel));
    }
  }
  return f;
}

bool has_position_modes(const Scenario& sc) {
  return std::any_of(sc.modes.begin(), sc.modes.end(), [](const ModeSpec& m) { return m.at_position.has_value(); });
}

bool needs_positions(const Scenario& sc) { return has_position_modes(sc) || sc.line.has_value(); }

LineProfile line_profile(const LineSpec& line) {
  LineProfile p;
  for (const LineSection& s : line.sections)
    p.sections.push_back({s.from * 1e-3, s.to * 1e-3, s.gradient_permille, s.tunnel, s.speed_limit * 3.6});
  for (const LineStation& st : line.stations) p.stations.push_back({st.position * 1e-3, st.name});
  return p;
}

std::vector<Interval> scenario_intervals(const Scenario& sc, const std::vector<FaultSpec>& faults, double end,
                                         const std::vector<double>& t, const std::vector<double>& x) {
  std::vector<Interval> out;
  if (!has_position_modes(sc)) {
    for (std::size_t i = 0; i < sc.modes.size(); ++i) {
      const double t0 = sc.modes[i].from;
      const double t1 = i + 1 < sc.modes.size() ? sc.modes[i + 1].from : end;
      if (t0 >= end) break;
      out.push_back({Interval::Kind::mode, t0, std::min(t1, end), mode_label(sc, i)});
    }
  } else if (x.size() == t.size()) {
    // The active mode is a function of (t, x) (ModeRegions): follow it along the recorded path.
    const ModeRegions regions(sc.modes);
    int current = -1;
    double start = 0.0, last = 0.0;
    for (std::size_t k = 0; k < t.size() && t[k] <= end; ++k) {
      if (!std::isfinite(x[k])) continue;
      const int m = regions.active(t[k], x[k]);
      if (m != current) {
        if (current >= 0) out.push_back({Interval::Kind::mode, start, t[k], mode_label(sc, static_cast<std::size_t>(current))});
        current = m;
        start = t[k];
      }
      last = t[k];
    }
    if (current >= 0 && last > start)
      out.push_back({Interval::Kind::mode, start, last, mode_label(sc, static_cast<std::size_t>(current))});
  }
  for (const FaultSpec& f : faults) {
    if (f.from >= end || f.to <= f.from) continue;
    out.push_back({Interval::Kind::fault, f.from, std::min(f.to, end), fault_label(f)});
  }
  return out;
}

}  // namespace hstsim::render
