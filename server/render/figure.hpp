#pragma once
// What the track-plot renderer draws: stacked panels sharing one time axis, in the spirit of the
// paper's Fig. 1 and Fig. 2. Plain data, built by the snapshot command (from a headless run) and
// by the server (from its history store); the renderer knows nothing of the engine.

#include <limits>
#include <optional>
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

/// One stretch of a line in the profile strip (the line a run follows, beyond the paper).
struct ProfileSection {
  double from_km = 0.0, to_km = 0.0;  // km along the line, to_km > from_km
  double gradient_permille = 0.0;     // per mille, + uphill in the running direction
  bool tunnel = false;
  double speed_limit_kmh = 0.0;       // km/h
};

struct ProfileStation {
  double at_km = 0.0;  // km
  std::string name;
};

/// The line under the train, drawn as a strip at the bottom of the figure with its own
/// position axis (km): tunnels shaded, the elevation (the gradient integrated along the line),
/// the speed limit as steps, the stations, and where the train is.
struct LineProfile {
  std::vector<ProfileSection> sections;  // sorted and contiguous; at least one
  std::vector<ProfileStation> stations;
  double train_km = std::numeric_limits<double>::quiet_NaN();  // the head at the window's end; NaN: not drawn
};

/// One entry of the figure-wide legend: the runs of a comparison, each drawn in its own colour in
/// several panels, named once in a row under the title.
struct LegendEntry {
  std::string label;  // e.g. "pid" or "pid (diverged at 812.3 s)"
  int color = 0;      // index into the theme's palette
  /// Drawn dashed; the print theme dashes every second entry anyway, as it does every second
  /// series of a panel (so entry k matches series k of the panels it names).
  bool dashed = false;
};

struct Figure {
  std::string title;              // e.g. the scenario name
  double t0 = 0.0, t1 = 0.0;      // s, the time window shown (t1 > t0)
  std::vector<Panel> panels;      // top to bottom; they share the time axis
  std::vector<Interval> intervals;
  std::string x_label = "t [s]";
  std::optional<LineProfile> profile;  // the line strip under the time axis, when the run follows a line
  /// The row under the title naming the compared runs (empty: no row, the layout as without it).
  std::vector<LegendEntry> legend;
};

enum class Theme { light, print };

struct RenderOptions {
  int width = 1280;   // px, 64..4096
  int height = 720;   // px, 64..4096
  Theme theme = Theme::light;
};

}  // namespace hstsim::render
