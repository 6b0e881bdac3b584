#pragma once
// Test support: one renderer per test process (as in the server: created once, reused), and the
// synthetic figures the pixel tests draw.

#include <cmath>
#include <numbers>

#include "png_image.hpp"
#include "server/render/renderer.hpp"

namespace hstsim::render::test {

inline Renderer& shared_renderer() {
  static const std::unique_ptr<Renderer> r = make_renderer("osmesa");
  return *r;
}

inline constexpr double kSpikeTime = 1234.567;  // s, the one non-zero sample of the spike panel
inline constexpr double kStepTime = 1000.5;     // s

inline double sine_value(double t) { return std::sin(2.0 * std::numbers::pi * t / 400.0); }

/// Three panels over [0, 2000] s: a sine on a fixed range, a step (auto range), and 2,000,001
/// zeros at 1 kHz but for one sample of 1 (auto range).
inline Figure sine_step_spike() {
  Figure f;
  f.title = "synthetic signals";
  f.t0 = 0.0;
  f.t1 = 2000.0;
  Panel sine;
  sine.title = "sine";
  sine.y_label = "s [m]";
  sine.y_min = -1.25;
  sine.y_max = 1.25;
  Series s{"sin(2π t / 400 s)", {}, {}, 0, false};
  for (int i = 0; i <= 20000; ++i) {
    s.t.push_back(i * 0.1);
    s.v.push_back(sine_value(i * 0.1));
  }
  sine.series.push_back(std::move(s));

  Panel step;
  step.title = "step";
  step.y_label = "u [-]";
  Series u{"step at 1000.5 s", {}, {}, 0, false};
  for (int i = 0; i <= 2000; ++i) {
    u.t.push_back(i);
    u.v.push_back(i < kStepTime ? 0.0 : 1.0);
  }
  step.series.push_back(std::move(u));

  Panel spike;
  spike.title = "one-sample spike in 2,000,001 samples";
  spike.y_label = "p [N]";
  Series p{"spike", {}, {}, 0, false};
  p.t.resize(2'000'001);
  p.v.assign(2'000'001, 0.0);
  for (std::size_t i = 0; i < p.t.size(); ++i) p.t[i] = static_cast<double>(i) * 1e-3;
  p.v[static_cast<std::size_t>(std::llround(kSpikeTime * 1e3))] = 1.0;
  spike.series.push_back(std::move(p));

  f.panels = {std::move(sine), std::move(step), std::move(spike)};
  return f;
}

/// The golden-image figure: two panels with modes, faults (two overlapping) and an instant, and
/// two curves of which one is dashed. Deterministic and small.
inline Figure golden_figure() {
  Figure f;
  f.title = "golden — modes, faults and an instant";
  f.t0 = 0.0;
  f.t1 = 600.0;
  Panel a;
  a.title = "position";
  a.y_label = "x [km]";
  Series x{"x (train)", {}, {}, -1, false}, xm{"xₘ (reference)", {}, {}, -1, true};
  for (int i = 0; i <= 6000; ++i) {
    const double t = i * 0.1;
    x.t.push_back(t);
    xm.t.push_back(t);
    x.v.push_back(0.05 * t + 2.0 * std::sin(t / 40.0));
    xm.v.push_back(0.05 * t + 2.0 * std::sin(t / 40.0) + 0.8 * std::exp(-t / 60.0));
  }
  a.series = {std::move(x), std::move(xm)};
  Panel b;
  b.title = "tracking error";
  b.y_label = "e [m]";
  Series e{"e = x − xₘ", {}, {}, -1, false};
  for (int i = 0; i <= 60000; ++i) {
    const double t = i * 0.01;
    e.t.push_back(t);
    e.v.push_back(-0.8 * std::exp(-t / 60.0) + (t > 300 ? 0.02 * std::sin(t * 3.0) : 0.0) + (i == 45000 ? 0.3 : 0.0));
  }
  b.series = {std::move(e)};
  f.panels = {std::move(a), std::move(b)};
  f.intervals = {{Interval::Kind::mode, 0, 200, "M1"},
                 {Interval::Kind::mode, 200, 420, "M2: tunnel"},
                 {Interval::Kind::mode, 420, 600, "M3: slope+curve"},
                 {Interval::Kind::fault, 150, 380, "motor 1: stuck at 200 kN"},
                 {Interval::Kind::fault, 300, 600, "motor 3: 50 % effective"},
                 {Interval::Kind::fault, 500, 500, "diverged"}};
  return f;
}

}  // namespace hstsim::render::test
