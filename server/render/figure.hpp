#pragma once
// What the track-plot renderer draws: stacked panels sharing one time axis, in the spirit of the
// paper's Fig. 1 and Fig. 2. Plain data, built by the snapshot command (from a headless run) and
// by the server (from its history store); the renderer knows nothing of the engine.

#include <string>
#include <vector>

namespace hstsim::render {

/// One curve, or one set of points. `t` and `v` have the same length and `t` is non-decreasing;
/// there may be millions of points (a 2000 s run at 1 kHz): the renderer decimates per pixel
/// column keeping min and max. `t` is the horizontal coordinate: time in the track plot, any
/// quantity in other figures (the x axis is labelled by Figure::x_label).
struct Series {
  std::string label;       // legend text, e.g. "x_m (reference)"
  std::vector<double> t;   // s, or the x axis' unit
  std::vector<double> v;   // in the panel's unit
  int color = -1;          // index into the theme's palette, -1 = next free
  bool dashed = false;
  /// A scatter: a dot at every point, not joined (one per pixel at most, so a million points
  /// cost no more than the plot's area).
  bool markers = false;
};

struct Panel {
  std::string title;   // e.g. "tracking error"
  std::string y_label; // with unit, e.g. "e [m]"
  std::vector<Series> series;
  /// Fixed y range; when min >= max the renderer picks round limits around the data.
  double y_min = 0.0, y_max = 0.0;
};

/// A shaded or marked stretch of time (a mode such as "tunnel", a fault on motor 3).
struct Interval {
  enum class Kind { mode, fault };
  Kind kind = Kind::mode;
  double t0 = 0.0, t1 = 0.0;  // s; t1 may equal t0 for an instant (drawn as a marker line)
  std::string label;
};

struct Figure {
  std::string title;              // e.g. the scenario name
  double t0 = 0.0, t1 = 0.0;      // s, the time window shown (t1 > t0)
  std::vector<Panel> panels;      // top to bottom; they share the time axis
  std::vector<Interval> intervals;
  std::string x_label = "t [s]";
};

enum class Theme { light, print };

struct RenderOptions {
  int width = 1280;   // px, 64..4096
  int height = 720;   // px, 64..4096
  Theme theme = Theme::light;
};

}  // namespace hstsim::render
