#include "server/render/figure_layout.hpp"

#include <algorithm>
#include <cmath>
#include <functional>

#include "server/render/snapshot_look.hpp"
#include "server/render/column_decimation.hpp"
#include "server/render/font_atlas.hpp"
#include "server/render/renderer.hpp"

namespace hstsim::render {

double FigureLayout::x_of(double t) const {
  const PixelRect& p = panels.front().plot;
  return p.x0 + (t - t0) / (t1 - t0) * p.width();
}

double FigureLayout::y_of(int panel, double v) const {
  const PanelLayout& pl = panels[static_cast<std::size_t>(panel)];
  return pl.plot.y1 - (v - pl.y_min) / (pl.y_max - pl.y_min) * pl.plot.height();
}

double FigureLayout::x_of_km(double km) const { return profile.x0 + (km - km0) / (km1 - km0) * profile.width(); }

double FigureLayout::y_of_elevation(double m) const {
  return profile.y1 - (m - elevation_min) / (elevation_max - elevation_min) * profile.height();
}

double FigureLayout::y_of_speed(double kmh) const { return profile.y1 - kmh / speed_max_kmh * profile.height(); }

std::vector<double> profile_elevations(const LineProfile& profile) {
  std::vector<double> z{0.0};
  for (const ProfileSection& s : profile.sections)
    z.push_back(z.back() + s.gradient_permille * 1e-3 * (s.to_km - s.from_km) * 1e3);
  return z;
}

namespace {

void validate_profile(const LineProfile& lp, const std::function<void(const std::string&)>& fail) {
  if (lp.sections.empty()) fail("the line profile has no section");
  for (std::size_t i = 0; i < lp.sections.size(); ++i) {
    const ProfileSection& s = lp.sections[i];
    const std::string name = "line profile section " + std::to_string(i);
    if (!std::isfinite(s.from_km) || !std::isfinite(s.to_km) || !(s.to_km > s.from_km))
      fail(name + ": [" + std::to_string(s.from_km) + ", " + std::to_string(s.to_km) + "] km is empty or not finite");
    if (!std::isfinite(s.gradient_permille) || !std::isfinite(s.speed_limit_kmh) || s.speed_limit_kmh < 0)
      fail(name + ": its gradient or speed limit is not a finite number (limit >= 0)");
    if (i > 0 && s.from_km != lp.sections[i - 1].to_km) fail(name + " does not start where the one before ends");
  }
}

void validate(const Figure& f, const RenderOptions& o) {
  auto fail = [](const std::string& m) { throw RenderError("cannot render the figure: " + m); };
  // The readers refuse these first (read_snapshot_look); a caller that builds options by hand
  // meets the same bounds here.
  const auto outside = [](int px) { return px < kMinImageSide || px > kMaxImageSide; };
  const std::string bounds = std::to_string(kMinImageSide) + ".." + std::to_string(kMaxImageSide);
  if (outside(o.width)) fail("width " + std::to_string(o.width) + " px is outside " + bounds);
  if (outside(o.height)) fail("height " + std::to_string(o.height) + " px is outside " + bounds);
  if (f.panels.empty()) fail("no panel");
  if (f.panels.size() > 16) fail(std::to_string(f.panels.size()) + " panels (at most 16)");
  if (!std::isfinite(f.t0) || !std::isfinite(f.t1) || !(f.t1 > f.t0))
    fail("the time window [" + std::to_string(f.t0) + ", " + std::to_string(f.t1) + "] is empty or not finite");
  for (std::size_t p = 0; p < f.panels.size(); ++p) {
    const Panel& panel = f.panels[p];
    if (!std::isfinite(panel.y_min) || !std::isfinite(panel.y_max))
      fail("panel " + std::to_string(p) + " (" + panel.title + "): its fixed y range is not finite");
    for (const Series& s : panel.series)
      if (s.t.size() != s.v.size())
        fail("series \"" + s.label + "\" of panel " + std::to_string(p) + " has " + std::to_string(s.t.size()) +
             " times but " + std::to_string(s.v.size()) + " values");
  }
  if (f.profile) validate_profile(*f.profile, fail);
  for (std::size_t i = 0; i < f.legend.size(); ++i)
    if (f.legend[i].color < 0) fail("legend entry " + std::to_string(i) + " (" + f.legend[i].label + ") has no colour");
}

/// The legend's entries side by side, centred over the plots (from their left edge when they do
/// not fit): a swatch, a gap, the label, a separator. The swatch geometry is the panels' legends'.
void place_legend(const Figure& f, FigureLayout& L, FontAtlas& fonts, int x0, int x1) {
  const FontMetrics hm = fonts.metrics(FontFace::regular, L.label_px);
  const int swatch = static_cast<int>(std::lround(22.0 * L.scale));
  const int sep = static_cast<int>(std::lround(2 * L.gap + 4.0 * L.scale));
  std::vector<int> label_w;
  int total = 0;
  for (const LegendEntry& e : f.legend) {
    label_w.push_back(fonts.text_width(FontFace::regular, L.tick_px, e.label));
    total += swatch + L.gap + label_w.back() + sep;
  }
  total -= sep;
  int x = std::max(x0, (x0 + x1 - total) / 2);
  L.legend.x0 = x0;
  L.legend.x1 = x1;
  L.legend_baseline = L.legend.y0 + hm.ascent;
  const int mid = L.legend_baseline - static_cast<int>(std::lround(hm.ascent * 0.35));
  const int half = std::max(1, static_cast<int>(std::lround(L.line_width * 1.3f * 0.5f)));
  for (std::size_t i = 0; i < f.legend.size(); ++i) {
    L.legend_swatches.push_back({x, mid - half, x + swatch, mid + half});
    x += swatch + L.gap;
    L.legend_label_x.push_back(x);
    x += label_w[i] + sep;
  }
}

/// Greedy interval colouring: each fault goes to the first lane free at its start.
int assign_lanes(const Figure& f, std::vector<int>& lane) {
  lane.assign(f.intervals.size(), -1);
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < f.intervals.size(); ++i)
    if (f.intervals[i].kind != Interval::Kind::mode) order.push_back(i);
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return f.intervals[a].t0 < f.intervals[b].t0; });
  std::vector<double> lane_end;  // s, where each lane becomes free
  for (std::size_t i : order) {
    const Interval& iv = f.intervals[i];
    if (iv.t1 < f.t0 || iv.t0 > f.t1) continue;
    int l = 0;
    while (l < static_cast<int>(lane_end.size()) && lane_end[static_cast<std::size_t>(l)] > iv.t0) ++l;
    if (l >= kMaxFaultLanes) l = kMaxFaultLanes - 1;  // the last lane takes the overflow
    if (l == static_cast<int>(lane_end.size())) lane_end.push_back(iv.t1);
    lane_end[static_cast<std::size_t>(l)] = std::max(lane_end[static_cast<std::size_t>(l)], iv.t1);
    lane[i] = l;
  }
  return static_cast<int>(lane_end.size());
}

bool has_modes(const Figure& f) {
  return std::any_of(f.intervals.begin(), f.intervals.end(), [&](const Interval& iv) {
    return iv.kind == Interval::Kind::mode && iv.t1 > f.t0 && iv.t0 < f.t1;
  });
}

int widest(FontAtlas& fonts, int px, const std::vector<std::string>& labels) {
  int w = 0;
  for (const std::string& s : labels) w = std::max(w, fonts.text_width(FontFace::regular, px, s));
  return w;
}

/// The ticks of a horizontal axis from lo to hi drawn over plot_width px (the time axis, the
/// profile strip's km axis): as many as fit with their labels apart by at least three gaps
/// (one tick per 100 px at scale 1 to start with, fewer until the widest label fits). Compact
/// figures draw no labels and keep the first choice. Needs L's scale, compact, tick_px and gap.
AxisTicks fit_ticks(double lo, double hi, double plot_width, const FigureLayout& L, FontAtlas& fonts) {
  AxisTicks ticks;
  for (double target = std::max(2.0, plot_width / (100.0 * L.scale)); target >= 1.0; target -= 1.0) {
    ticks = make_ticks(lo, hi, nice_step(lo, hi, target));
    if (L.compact) break;
    const double spacing = ticks.step / (hi - lo) * plot_width;
    if (widest(fonts, L.tick_px, ticks.labels) + 3 * L.gap <= spacing) break;
  }
  return ticks;
}

/// The y range and ticks of one panel, once its height is known.
void scale_panel(const Panel& panel, PanelLayout& pl, double t0, double t1, double target) {
  ValueRange range;
  for (const Series& s : panel.series) {
    const ValueRange r = finite_range(s.t, s.v, t0, t1);
    range.lo = std::min(range.lo, r.lo);
    range.hi = std::max(range.hi, r.hi);
  }
  pl.has_data = !range.empty();
  if (panel.y_min < panel.y_max) {
    pl.y_min = panel.y_min;
    pl.y_max = panel.y_max;
  } else {
    pl.y_min = range.empty() ? 0.0 : range.lo;
    pl.y_max = range.empty() ? 1.0 : range.hi;
    round_limits(pl.y_min, pl.y_max, target);
  }
  pl.y_ticks = make_ticks(pl.y_min, pl.y_max, nice_step(pl.y_min, pl.y_max, target));
}

/// The profile strip's axes: km from the first section's start to the last one's end, ticks as
/// many as fit (as the time axis's), the elevation with a margin so that the line never runs along the frame.
void scale_profile(const LineProfile& lp, FigureLayout& L, FontAtlas& fonts) {
  L.km0 = lp.sections.front().from_km;
  L.km1 = lp.sections.back().to_km;
  const std::vector<double> z = profile_elevations(lp);
  double lo = *std::min_element(z.begin(), z.end()), hi = *std::max_element(z.begin(), z.end());
  const double margin = std::max(1.0, 0.15 * (hi - lo));
  L.elevation_min = lo - margin;
  L.elevation_max = hi + margin;
  double vmax = 0.0;
  for (const ProfileSection& sec : lp.sections) vmax = std::max(vmax, sec.speed_limit_kmh);
  // The highest limit a little under the top edge, at a round number.
  L.speed_max_kmh = vmax > 0 ? std::ceil(vmax * 1.15 / 50.0) * 50.0 : 1.0;
  L.km_ticks = fit_ticks(L.km0, L.km1, L.profile.width(), L, fonts);
}

/// A base size [px at 1280 x 720] at the figure's scale.
int scaled(double base, double scale) { return static_cast<int>(std::lround(base * scale)); }

/// The layout's frame: the image, the time range, a slot per panel, the fault lanes.
FigureLayout start_layout(const Figure& f, const RenderOptions& o) {
  FigureLayout L;
  L.width = o.width;
  L.height = o.height;
  L.t0 = f.t0;
  L.t1 = f.t1;
  L.panels.resize(f.panels.size());
  L.fault_lanes = assign_lanes(f, L.lane);
  return L;
}

/// The text and stroke sizes. Text scales with the square root of the size: a 4K image gets
/// larger text, not four times.
void size_text(FigureLayout& L, const RenderOptions& o) {
  const double s = std::clamp(std::sqrt(std::min(o.width / 1280.0, o.height / 720.0)), 0.75, 2.0);
  L.scale = s;
  L.tick_px = scaled(12, s);
  L.label_px = scaled(13, s);
  L.title_px = scaled(15, s);
  L.small_px = scaled(11, s);
  L.pad = scaled(10, s);
  L.gap = scaled(4, s);
  L.tick_len = scaled(5, s);
  L.line_width = static_cast<float>(1.5 * s);
}

/// The line metrics of the four text sizes.
struct TextRows {
  FontMetrics tick, label, title, small;
};

TextRows text_rows(const FigureLayout& L, FontAtlas& fonts) {
  return {fonts.metrics(FontFace::regular, L.tick_px), fonts.metrics(FontFace::regular, L.label_px),
          fonts.metrics(FontFace::bold, L.title_px), fonts.metrics(FontFace::regular, L.small_px)};
}

/// Vertical: title, strips, then the panels (header row + plot each), then the time axis and the
/// profile strip. Returns the height of each panel's plot (the last ones may be 1 px taller).
int place_rows(const Figure& f, const RenderOptions& o, FigureLayout& L, const TextRows& m, bool modes, bool compact) {
  const int n = static_cast<int>(f.panels.size());
  L.compact = compact;
  const int pad = compact ? 2 : L.pad;
  int y = pad;
  L.title = {};
  if (!compact && !f.title.empty()) {
    L.title = {0, y, o.width, y + m.title.line_height};
    y = L.title.y1 + L.gap;
  }
  L.legend = {};
  if (!compact && !f.legend.empty()) {
    L.legend = {0, y, 0, y + m.label.line_height};
    y = L.legend.y1 + L.gap;
  }
  const int strip_row = compact ? 3 : m.small.line_height + 2;
  L.mode_strip = {};
  L.fault_strip = {};
  if (modes) {
    L.mode_strip = {0, y, 0, y + strip_row};
    y = L.mode_strip.y1 + (compact ? 1 : 2);
  }
  if (L.fault_lanes > 0) {
    L.fault_strip = {0, y, 0, y + L.fault_lanes * strip_row};
    y = L.fault_strip.y1 + (compact ? 1 : 2);
  }
  if (modes || L.fault_lanes > 0) y += compact ? 1 : L.gap;
  const int header = compact ? 0 : m.label.line_height + L.gap;
  const int panel_gap = compact ? 2 : scaled(12, L.scale);
  const int bottom = compact ? pad : L.tick_len + L.gap + m.tick.line_height + L.gap + m.label.line_height + pad;
  // The profile strip under the time axis: a legend row, the strip, its own km axis.
  const int strip_h = !f.profile ? 0
                      : compact  ? std::max(6, o.height / 10)
                                 : std::clamp(static_cast<int>(std::lround(0.12 * o.height)), scaled(36, L.scale), scaled(120, L.scale));
  const int profile_block = !f.profile ? 0
                            : compact  ? 2 + strip_h
                                       : 2 * L.gap + header + strip_h + L.tick_len + L.gap + m.tick.line_height + L.gap +
                                            m.label.line_height;
  const int avail = o.height - y - bottom - profile_block - n * header - (n - 1) * panel_gap;
  const int each = avail / n;
  int extra = avail - each * n;
  for (int p = 0; p < n; ++p) {
    PanelLayout& pl = L.panels[static_cast<std::size_t>(p)];
    pl.header = compact ? PixelRect{0, y, 0, y} : PixelRect{0, y, 0, y + header};
    y += header;
    const int h = each + (extra-- > 0 ? 1 : 0);
    pl.plot = {0, y, 0, y + h};
    y += h + panel_gap;
  }
  L.x_labels_baseline = L.panels.back().plot.y1 + 1 + L.tick_len + L.gap + m.tick.ascent;
  L.x_title_baseline = L.x_labels_baseline + m.tick.descent + L.gap + m.label.ascent;
  L.profile = L.profile_header = {};
  if (f.profile) {
    int py = compact ? L.panels.back().plot.y1 + 2 : L.x_title_baseline + m.label.descent + 2 * L.gap;
    if (!compact) {
      L.profile_header = {0, py, 0, py + header};
      py += header;
    }
    L.profile = {0, py, 0, py + strip_h};
    L.km_labels_baseline = L.profile.y1 + 1 + L.tick_len + L.gap + m.tick.ascent;
    L.km_title_baseline = L.km_labels_baseline + m.tick.descent + L.gap + m.label.ascent;
  }
  return each;
}

/// The rows at full size, else compact (no text) when the image is narrow or the plots would be
/// too low for their tick labels; throws when even compact plots would not fit.
void fit_rows(const Figure& f, const RenderOptions& o, FigureLayout& L, const TextRows& m, bool modes) {
  int plot_h = place_rows(f, o, L, m, modes, false);
  if (o.width < 320 || plot_h < std::max(24, 2 * m.tick.line_height)) plot_h = place_rows(f, o, L, m, modes, true);
  if (plot_h < 2)
    throw RenderError("cannot render the figure: " + std::to_string(o.height) + " px is too short for " +
                      std::to_string(f.panels.size()) + " panels");
}

/// The y ranges and ticks of every panel, and the widest y tick label (0 for a compact figure):
/// the labels decide the left margin.
int scale_panels(const Figure& f, FigureLayout& L, FontAtlas& fonts) {
  int label_w = 0;
  for (std::size_t p = 0; p < f.panels.size(); ++p) {
    PanelLayout& pl = L.panels[p];
    const double target = std::max(2.0, pl.plot.height() / (38.0 * L.scale));
    scale_panel(f.panels[p], pl, f.t0, f.t1, target);
    if (!L.compact) label_w = std::max(label_w, widest(fonts, L.tick_px, pl.y_ticks.labels));
  }
  return label_w;
}

/// Horizontal: the left margin holds the y title and tick labels (and the strips' names), the
/// right one a little room; every row spans the plot columns between. Throws when too narrow.
void place_columns(const Figure& f, const RenderOptions& o, FigureLayout& L, FontAtlas& fonts, const TextRows& m,
                   bool modes, int label_w) {
  int x0 = 2, x1 = o.width - 2;
  if (!L.compact) {
    if (modes) label_w = std::max(label_w, fonts.text_width(FontFace::regular, L.small_px, "mode"));
    if (L.fault_lanes > 0) label_w = std::max(label_w, fonts.text_width(FontFace::regular, L.small_px, "fault"));
    L.y_title_x = L.pad;
    x0 = L.pad + m.label.line_height + L.gap + label_w + L.gap + L.tick_len + 1;
    x1 = o.width - scaled(22, L.scale);
  }
  if (x1 - x0 < 16)
    throw RenderError("cannot render the figure: " + std::to_string(o.width) + " px is too narrow for the axis labels");
  for (PanelLayout& pl : L.panels) {
    pl.plot.x0 = pl.header.x0 = x0;
    pl.plot.x1 = pl.header.x1 = x1;
  }
  if (f.profile) {
    L.profile.x0 = L.profile_header.x0 = x0;
    L.profile.x1 = L.profile_header.x1 = x1;
    if (L.profile_header.height() == 0) L.profile_header = {};
    scale_profile(*f.profile, L, fonts);
  }
  if (L.legend.height() > 0) place_legend(f, L, fonts, x0, x1);
  L.mode_strip.x0 = L.fault_strip.x0 = x0;
  L.mode_strip.x1 = L.fault_strip.x1 = x1;
  if (L.mode_strip.height() == 0) L.mode_strip = {};
  if (L.fault_strip.height() == 0) L.fault_strip = {};
}

}  // namespace

FigureLayout layout_figure(const Figure& f, const RenderOptions& o, FontAtlas& fonts) {
  validate(f, o);
  FigureLayout L = start_layout(f, o);
  size_text(L, o);
  const TextRows rows = text_rows(L, fonts);
  const bool modes = has_modes(f);
  fit_rows(f, o, L, rows, modes);
  place_columns(f, o, L, fonts, rows, modes, scale_panels(f, L, fonts));
  L.x_ticks = fit_ticks(f.t0, f.t1, L.panels.front().plot.width(), L, fonts);
  return L;
}

}  // namespace hstsim::render
