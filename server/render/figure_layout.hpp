#pragma once
// Where everything of a Figure goes on the image, decided before anything is drawn: the plot
// rectangles, the axis ranges and ticks, the font sizes. Exposed so that tests (and the server's
// hover readouts, later) can map data to pixels exactly as the renderer did.
//
// Pixel coordinates are image coordinates: origin at the top-left corner, y down, pixel (i, j)
// covering [i, i+1) x [j, j+1), so its centre is (i + 0.5, j + 0.5). PNG rows are stored in the
// same order.

#include <string>
#include <vector>

#include "server/render/axis_ticks.hpp"
#include "server/render/figure.hpp"

namespace hstsim::render {

class FontAtlas;

/// A rectangle of whole pixels, [x0, x1) x [y0, y1), in image coordinates.
struct PixelRect {
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // px
  int width() const { return x1 - x0; }
  int height() const { return y1 - y0; }
  bool empty() const { return x1 <= x0 || y1 <= y0; }
  bool contains(int x, int y) const { return x >= x0 && x < x1 && y >= y0 && y < y1; }
};

struct PanelLayout {
  PixelRect plot;    // the data area: time runs from plot.x0 to plot.x1, values from plot.y1 up to plot.y0
  PixelRect header;  // the row above it: panel title (left) and legend (right); empty when compact
  double y_min = 0.0, y_max = 1.0;  // panel units at the bottom and top edges of `plot`
  AxisTicks y_ticks;
  bool has_data = false;  // some series has a finite sample in the window
};

/// Fault intervals (and instants) are stacked in lanes so that overlapping ones stay readable.
inline constexpr int kMaxFaultLanes = 4;

struct FigureLayout {
  int width = 0, height = 0;  // px
  double t0 = 0.0, t1 = 1.0;  // s, at the left and right edges of every plot
  /// Too small for text: no titles, labels, legends or strip captions; curves and frames only.
  bool compact = false;
  double scale = 1.0;  // -, sizes below are the 1280x720 ones times this
  int tick_px = 12, label_px = 13, title_px = 15, small_px = 11;  // font sizes, px
  int pad = 10, gap = 4, tick_len = 5;                           // px
  float line_width = 1.5f;                                       // px, the curves
  PixelRect title;        // the figure title's row (empty when there is no title)
  /// The figure-wide legend's row under the title (empty without Figure::legend, or compact),
  /// and per entry the box of its swatch (a line along the box's middle, rows y0..y1-1) and the x where
  /// its label starts; the labels' baseline is legend_baseline.
  PixelRect legend;
  std::vector<PixelRect> legend_swatches;
  std::vector<int> legend_label_x;
  int legend_baseline = 0;  // px
  PixelRect mode_strip;   // the row of mode blocks above the panels (empty without modes)
  PixelRect fault_strip;  // the fault lanes under it (empty without faults)
  int fault_lanes = 0;
  std::vector<int> lane;  // per Figure::intervals entry: its fault lane, -1 for modes
  std::vector<PanelLayout> panels;  // as Figure::panels
  AxisTicks x_ticks;
  int x_labels_baseline = 0;  // px, of the tick labels under the bottom panel
  int x_title_baseline = 0;   // px
  int y_title_x = 0;          // px, left edge of the rotated y-axis titles

  /// The line profile strip (empty without Figure::profile): its own position axis, km0 at
  /// profile.x0 to km1 at profile.x1; the elevation (m, relative to the line's start) and the
  /// speed limit (km/h, 0 at the bottom edge) each scaled to the strip's height.
  PixelRect profile;
  PixelRect profile_header;  // its legend row (empty when compact)
  double km0 = 0.0, km1 = 1.0;
  double elevation_min = 0.0, elevation_max = 1.0;  // m, at the bottom and top edges
  double speed_max_kmh = 1.0;                       // km/h at the top edge
  AxisTicks km_ticks;
  int km_labels_baseline = 0;  // px
  int km_title_baseline = 0;   // px

  /// The horizontal pixel coordinate of time t (s): plot.x0 at t0, plot.x1 at t1, linear.
  double x_of(double t) const;
  /// The vertical pixel coordinate of value v in panel p: plot.y1 at y_min, plot.y0 at y_max.
  double y_of(int panel, double v) const;
  /// In the profile strip: the horizontal pixel coordinate of a position (km), and the vertical
  /// ones of an elevation (m) and of a speed (km/h).
  double x_of_km(double km) const;
  double y_of_elevation(double m) const;
  double y_of_speed(double kmh) const;
};

/// The elevation (m) at the start of every section and at the end of the last, relative to the
/// line's start: the gradient integrated along the line (one more entry than sections).
std::vector<double> profile_elevations(const LineProfile& profile);

/// Lays the figure out on an image of options.width x options.height. Throws RenderError for a
/// figure that cannot be drawn (size out of 64..4096, no panel, t1 <= t0, a series whose t and v
/// differ in length, a non-finite fixed y range), naming what is wrong.
FigureLayout layout_figure(const Figure& figure, const RenderOptions& options, FontAtlas& fonts);

}  // namespace hstsim::render
