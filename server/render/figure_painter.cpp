#include "server/render/figure_painter.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "server/render/column_decimation.hpp"

namespace hstsim::render {

namespace {

enum class Align { left, center, right };

class Painter {
 public:
  Painter(const Figure& f, const FigureLayout& L, const ThemeStyle& st, FontAtlas& fonts, DrawList& out)
      : f_(f), L_(L), st_(st), fonts_(fonts), out_(out) {}

  void paint() {
    // The background is the GL clear colour: llvmpipe clears a tile far faster than it shades one.
    out_.clear();
    for (std::size_t p = 0; p < L_.panels.size(); ++p) panel_body(p);
    strips();
    for (std::size_t p = 0; p < L_.panels.size(); ++p) panel_frame(p);
    if (f_.profile) profile_strip(*f_.profile);
    if (L_.compact) return;
    if (!L_.title.empty())
      text(FontFace::bold, L_.title_px, fitted_title(), L_.width * 0.5f,
           static_cast<float>(L_.title.y0 + fonts_.metrics(FontFace::bold, L_.title_px).ascent), st_.text,
           Align::center);
    if (!L_.legend.empty()) legend();
    time_axis();
    for (std::size_t p = 0; p < L_.panels.size(); ++p) panel_text(p);
  }

 private:
  // ---- pieces -------------------------------------------------------------------------------

  void panel_body(std::size_t p) {
    const PanelLayout& pl = L_.panels[p];
    const PixelRect& r = pl.plot;
    if (!(st_.plot_background == st_.background)) out_.fill_rect(r.x0, r.y0, r.x1, r.y1, st_.plot_background);
    out_.set_clip(r);
    bands(r);
    grid(pl);
    curves(p);
    events(r);
    out_.clear_clip();
  }

  /// Every other mode tinted; faults tinted or hatched.
  void bands(const PixelRect& r) {
    int mode_ordinal = 0;
    for (const Interval& iv : f_.intervals) {
      if (iv.kind != Interval::Kind::mode) continue;
      if (mode_ordinal++ % 2 == 1) {
        const auto [a, b] = span_px(iv);
        if (b > a) out_.fill_rect(a, r.y0, b, r.y1, st_.mode_band);
      }
    }
    for (const Interval& iv : f_.intervals) {
      if (iv.kind != Interval::Kind::fault || !(iv.t1 > iv.t0)) continue;
      const auto [a, b] = span_px(iv);
      if (!(b > a)) continue;
      if (!st_.hatch_faults) {
        out_.fill_rect(a, r.y0, b, r.y1, st_.fault_band);
        continue;
      }
      PixelRect band{static_cast<int>(a), r.y0, static_cast<int>(b), r.y1};
      band.x0 = std::max(band.x0, r.x0);
      band.x1 = std::min(band.x1, r.x1);
      if (band.empty()) continue;
      out_.set_clip(band);
      const float spacing = static_cast<float>(7.0 * L_.scale);
      const float h = static_cast<float>(r.height());
      for (float x = a - h; x < b; x += spacing)
        out_.segment({x, static_cast<float>(r.y1)}, {x + h, static_cast<float>(r.y0)}, 1.0f, st_.fault_band);
      out_.set_clip(r);
    }
  }

  void grid(const PanelLayout& pl) {
    const PixelRect& r = pl.plot;
    for (double t : L_.x_ticks.values) {
      const int x = static_cast<int>(std::floor(L_.x_of(t)));
      if (x > r.x0 && x < r.x1 - 1) out_.fill_rect(x, r.y0, x + 1, r.y1, st_.grid);
    }
    const int p = static_cast<int>(&pl - L_.panels.data());
    for (double v : pl.y_ticks.values) {
      const int y = static_cast<int>(std::floor(L_.y_of(p, v)));
      if (y > r.y0 && y < r.y1 - 1) out_.fill_rect(r.x0, y, r.x1, y + 1, st_.grid);
    }
  }

  void curves(std::size_t p) {
    const Panel& panel = f_.panels[p];
    const PanelLayout& pl = L_.panels[p];
    const int columns = pl.plot.width();
    const double ax = pl.plot.width() / (L_.t1 - L_.t0);
    const double ay = pl.plot.height() / (pl.y_max - pl.y_min);
    for (std::size_t k = 0; k < panel.series.size(); ++k) {
      const Series& s = panel.series[k];
      if (s.markers) {
        dots(pl, s, color(panel, k));
        continue;
      }
      decimate_min_max(s.t, s.v, L_.t0, L_.t1, columns, kept_);
      points_.clear();
      for (std::size_t i : kept_) {
        if (i == kBreak) {
          points_.push_back({NAN, NAN});
          continue;
        }
        // Far outside the plot (a huge value on a fixed range) is clamped: the scissor cuts the
        // stroke at the edge anyway and floats stay exact near the plot.
        const double x = pl.plot.x0 + (s.t[i] - L_.t0) * ax;
        const double y = std::clamp(pl.plot.y1 - (s.v[i] - pl.y_min) * ay, -1e5, 1e5);
        points_.push_back({static_cast<float>(x), static_cast<float>(y)});
      }
      out_.polyline(points_, L_.line_width, color(panel, k), dashed(panel, k) ? static_cast<float>(6.0 * L_.scale) : 0.0f);
    }
  }

  /// A dot at the first point that falls in each pixel of the plot.
  void dots(const PanelLayout& pl, const Series& s, Rgba c) {
    const PixelRect& r = pl.plot;
    lit_.assign(static_cast<std::size_t>(r.width()) * static_cast<std::size_t>(r.height()), false);
    const double ax = r.width() / (L_.t1 - L_.t0);
    const double ay = r.height() / (pl.y_max - pl.y_min);
    const float diameter = marker_diameter();
    for (std::size_t i = 0; i < s.t.size(); ++i) {
      if (!std::isfinite(s.t[i]) || !std::isfinite(s.v[i]) || s.t[i] < L_.t0 || s.t[i] > L_.t1) continue;
      const double x = r.x0 + (s.t[i] - L_.t0) * ax;
      const double y = r.y1 - (s.v[i] - pl.y_min) * ay;
      const int ix = std::clamp(static_cast<int>(std::floor(x)), r.x0, r.x1 - 1);
      const int iy = static_cast<int>(std::floor(y));
      if (iy < r.y0 - 1 || iy > r.y1) continue;  // off a fixed range (the edge rows keep their dots)
      const std::size_t cell = static_cast<std::size_t>(std::clamp(iy, r.y0, r.y1 - 1) - r.y0) * r.width() + (ix - r.x0);
      if (lit_[cell]) continue;
      lit_[cell] = true;
      const PointF p{static_cast<float>(x), static_cast<float>(y)};
      out_.segment(p, p, diameter, c);
    }
  }

  float marker_diameter() const { return static_cast<float>(5.0 * L_.scale); }

  void events(const PixelRect& r) {
    for (const Interval& iv : f_.intervals) {
      if (iv.kind == Interval::Kind::mode || iv.t1 > iv.t0) continue;
      if (iv.t0 < L_.t0 || iv.t0 > L_.t1) continue;
      const float x = static_cast<float>(L_.x_of(iv.t0));
      out_.segment({x, static_cast<float>(r.y0)}, {x, static_cast<float>(r.y1)}, 1.5f, st_.event_line,
                   static_cast<float>(4.0 * L_.scale));
    }
  }

  void strips() {
    const int x0 = L_.panels.front().plot.x0, x1 = L_.panels.front().plot.x1;
    const FontMetrics m = fonts_.metrics(FontFace::regular, L_.small_px);
    if (!L_.mode_strip.empty()) {
      const PixelRect& s = L_.mode_strip;
      out_.set_clip(s);
      int ordinal = 0;
      for (const Interval& iv : f_.intervals) {
        if (iv.kind != Interval::Kind::mode) continue;
        const auto [a, b] = span_px(iv);
        const Rgba c = st_.mode_strip[ordinal++ % 2];
        if (!(b > a)) continue;
        out_.fill_rect(a, s.y0, b, s.y1, c);
        if (!L_.compact) fitted_label(iv.label, std::max(a, float(x0)), std::min(b, float(x1)), s, m, st_.text);
      }
      out_.clear_clip();
      if (!L_.compact) caption("mode", s, m);
    }
    if (!L_.fault_strip.empty()) {
      const PixelRect& s = L_.fault_strip;
      const int row = s.height() / std::max(1, L_.fault_lanes);
      for (std::size_t i = 0; i < f_.intervals.size(); ++i) {
        const Interval& iv = f_.intervals[i];
        const int lane = L_.lane[i];
        if (lane < 0) continue;
        PixelRect cell{x0, s.y0 + lane * row, x1, s.y0 + (lane + 1) * row};
        out_.set_clip(cell);
        auto [a, b] = span_px(iv);
        if (!(iv.t1 > iv.t0)) {
          out_.fill_rect(std::floor(a), cell.y0, std::floor(a) + 2, cell.y1, st_.event_line);
          if (!L_.compact) fitted_label(iv.label, a + 3, float(x1), cell, m, st_.event_line, Align::left);
        } else {
          // One pixel of background at the start tells back-to-back faults apart.
          out_.fill_rect(a + 1, cell.y0 + 1, b, cell.y1, st_.fault_strip);
          if (!L_.compact) fitted_label(iv.label, std::max(a, float(x0)), std::min(b, float(x1)), cell, m, st_.fault_text, Align::left);
        }
      }
      out_.clear_clip();
      if (!L_.compact) caption("fault", s, m);
    }
  }

  void panel_frame(std::size_t p) {
    const PanelLayout& pl = L_.panels[p];
    const PixelRect& r = pl.plot;
    frame(r);
    if (L_.compact) return;
    const int w = frame_px();
    for (double v : pl.y_ticks.values) {
      const int y = static_cast<int>(std::floor(L_.y_of(static_cast<int>(p), v)));
      out_.fill_rect(r.x0 - w - L_.tick_len, y, r.x0 - w, y + w, st_.frame);
    }
    ticks_below(r, L_.x_ticks, [&](double t) { return L_.x_of(t); });
  }

  void time_axis() {
    axis_labels(L_.x_ticks, [&](double t) { return L_.x_of(t); }, L_.x_labels_baseline);
    axis_title(f_.x_label, L_.x_ticks, L_.panels.back().plot, L_.x_title_baseline);
  }

  /// The line under the train: tunnels shaded over the strip's height, the elevation and the
  /// speed limit (dashed in print) over them, stations as thin lines, the train as a bold one
  /// with a wedge on top; then the km axis and the legend (not when compact).
  void profile_strip(const LineProfile& lp) {
    const PixelRect& r = L_.profile;
    const int w = frame_px();
    if (!(st_.plot_background == st_.background)) out_.fill_rect(r.x0, r.y0, r.x1, r.y1, st_.plot_background);
    out_.set_clip(r);
    auto xk = [&](double km) { return static_cast<float>(L_.x_of_km(km)); };
    for (const ProfileSection& sec : lp.sections)
      if (sec.tunnel) out_.fill_rect(std::floor(xk(sec.from_km)), r.y0, std::floor(xk(sec.to_km)), r.y1, st_.tunnel);
    for (const ProfileStation& st : lp.stations) {
      const float x = std::floor(xk(st.at_km));
      out_.fill_rect(x, r.y0, x + w, r.y1, st_.station);
    }
    const std::vector<double> z = profile_elevations(lp);
    points_.clear();
    for (std::size_t i = 0; i < z.size(); ++i) {
      const double km = i < lp.sections.size() ? lp.sections[i].from_km : lp.sections.back().to_km;
      points_.push_back({xk(km), static_cast<float>(L_.y_of_elevation(z[i]))});
    }
    out_.polyline(points_, L_.line_width, st_.elevation);
    points_.clear();
    for (const ProfileSection& sec : lp.sections) {
      const float y = static_cast<float>(L_.y_of_speed(sec.speed_limit_kmh));
      points_.push_back({xk(sec.from_km), y});
      points_.push_back({xk(sec.to_km), y});
    }
    out_.polyline(points_, L_.line_width, st_.speed_limit, st_.dash_odd_series ? static_cast<float>(6.0 * L_.scale) : 0.0f);
    if (std::isfinite(lp.train_km)) {
      const float x = xk(std::clamp(lp.train_km, L_.km0, L_.km1));
      const float half = static_cast<float>(5.0 * L_.scale);
      out_.segment({x, static_cast<float>(r.y0)}, {x, static_cast<float>(r.y1)}, static_cast<float>(2.5 * L_.scale), st_.train);
      out_.segment({x - half, static_cast<float>(r.y0) + half * 0.5f}, {x + half, static_cast<float>(r.y0) + half * 0.5f},
                   half, st_.train);
    }
    out_.clear_clip();
    frame(r);
    if (L_.compact) return;
    const auto x_of_km = [&](double km) { return L_.x_of_km(km); };
    ticks_below(r, L_.km_ticks, x_of_km);
    // The km labels centre on the tick's pixel column (floored), the time labels on the exact
    // position: kept so, as these strips have always been drawn.
    axis_labels(L_.km_ticks, [&](double km) { return std::floor(x_of_km(km)); }, L_.km_labels_baseline);
    axis_title("position along the line [km]", L_.km_ticks, r, L_.km_title_baseline);
    // Legend: what the strip's two scales mean, with the numbers that set them.
    const FontMetrics hm = fonts_.metrics(FontFace::regular, L_.label_px);
    const PixelRect& h = L_.profile_header;
    const float base = static_cast<float>(h.y0 + hm.ascent);
    text(FontFace::regular, L_.label_px, "line", static_cast<float>(h.x0), base, st_.text, Align::left);
    const double zlo = *std::min_element(z.begin(), z.end()), zhi = *std::max_element(z.begin(), z.end());
    char elev[64], limit[64];
    std::snprintf(elev, sizeof elev, "elevation (%.0f m to %+.0f m)", zlo, zhi);
    std::snprintf(limit, sizeof limit, "speed limit (0 to %.0f km/h)", L_.speed_max_kmh);
    struct Item { const char* label; Rgba c; int kind; };  // kind: 0 line, 1 dashed line, 2 block, 3 bar
    const Item items[] = {{limit, st_.speed_limit, st_.dash_odd_series ? 1 : 0}, {elev, st_.elevation, 0},
                          {"tunnel", st_.tunnel, 2}, {"station", st_.station, 3}, {"train", st_.train, 3}};
    const float swatch = static_cast<float>(22.0 * L_.scale);
    const float sep = static_cast<float>(2 * L_.gap + 4.0 * L_.scale);
    float total = 0;
    for (const Item& it : items) total += swatch + L_.gap + fonts_.text_width(FontFace::regular, L_.tick_px, it.label) + sep;
    float x = std::max(static_cast<float>(h.x0) + 60.0f * static_cast<float>(L_.scale), static_cast<float>(h.x1) - total + sep);
    const float mid = base - static_cast<float>(std::lround(hm.ascent * 0.35));
    for (const Item& it : items) {
      if (it.kind == 2) out_.fill_rect(std::floor(x), std::floor(mid - 5), std::floor(x + swatch), std::floor(mid + 5), it.c);
      else if (it.kind == 3) out_.fill_rect(std::floor(x + swatch * 0.5f) - 1, std::floor(mid - 6), std::floor(x + swatch * 0.5f) + 2, std::floor(mid + 6), it.c);
      else out_.segment({x, mid}, {x + swatch, mid}, L_.line_width * 1.3f, it.c, it.kind == 1 ? static_cast<float>(6.0 * L_.scale) : 0.0f);
      x += swatch + L_.gap;
      x += text(FontFace::regular, L_.tick_px, it.label, x, base, st_.text, Align::left) + sep;
    }
    for (const ProfileStation& st : lp.stations) {
      const float sx = xk(st.at_km);
      const FontMetrics m = fonts_.metrics(FontFace::regular, L_.small_px);
      const int tw = fonts_.text_width(FontFace::regular, L_.small_px, st.name);
      const float left = std::clamp(sx + L_.gap, static_cast<float>(r.x0 + 2), static_cast<float>(r.x1 - tw - 2));
      text(FontFace::regular, L_.small_px, st.name, left, static_cast<float>(r.y1 - m.descent - 2), st_.text, Align::left);
    }
  }

  /// The figure-wide legend (the compared runs): the swatches and labels where the layout put them.
  void legend() {
    for (std::size_t i = 0; i < f_.legend.size(); ++i) {
      const LegendEntry& e = f_.legend[i];
      const PixelRect& sw = L_.legend_swatches[i];
      const float mid = static_cast<float>(sw.y0 + sw.y1) * 0.5f;
      const bool dash = e.dashed || (st_.dash_odd_series && i % 2 == 1);
      out_.segment({static_cast<float>(sw.x0), mid}, {static_cast<float>(sw.x1), mid}, L_.line_width * 1.3f,
                   st_.palette[static_cast<std::size_t>(e.color) % st_.palette.size()],
                   dash ? static_cast<float>(6.0 * L_.scale) : 0.0f);
      text(FontFace::regular, L_.tick_px, e.label, static_cast<float>(L_.legend_label_x[i]),
           static_cast<float>(L_.legend_baseline), st_.text, Align::left);
    }
  }

  void panel_text(std::size_t p) {
    const Panel& panel = f_.panels[p];
    const PanelLayout& pl = L_.panels[p];
    const PixelRect& r = pl.plot;
    const FontMetrics tm = fonts_.metrics(FontFace::regular, L_.tick_px);
    const int w = frame_px();

    // Tick labels, vertically centred on their ticks and kept inside the image.
    for (std::size_t i = 0; i < pl.y_ticks.values.size(); ++i) {
      const double y = L_.y_of(static_cast<int>(p), pl.y_ticks.values[i]);
      float base = static_cast<float>(std::lround(y + (tm.ascent - tm.descent) * 0.5));
      base = std::clamp(base, static_cast<float>(tm.ascent), static_cast<float>(L_.height - tm.descent));
      text(FontFace::regular, L_.tick_px, pl.y_ticks.labels[i], static_cast<float>(r.x0 - w - L_.tick_len - L_.gap), base,
           st_.text_muted, Align::right);
    }

    // The axis title, rotated, centred on the plot.
    if (!panel.y_label.empty()) {
      const FontMetrics lm = fonts_.metrics(FontFace::regular, L_.label_px);
      const int tw = fonts_.text_width(FontFace::regular, L_.label_px, panel.y_label);
      const float start = std::min(static_cast<float>(L_.height - 1), (r.y0 + r.y1 + tw) * 0.5f);
      text_up(L_.label_px, panel.y_label, static_cast<float>(L_.y_title_x + lm.ascent), start, st_.text);
    }

    // Header: title on the left, legend on the right; the legend wins when both do not fit.
    const FontMetrics hm = fonts_.metrics(FontFace::regular, L_.label_px);
    const float base = static_cast<float>(pl.header.y0 + hm.ascent);
    const float swatch = static_cast<float>(22.0 * L_.scale);
    const float sep = static_cast<float>(2 * L_.gap + 4.0 * L_.scale);
    float legend_w = 0;
    for (const Series& s : panel.series)
      if (!s.label.empty())
        legend_w += swatch + L_.gap + fonts_.text_width(FontFace::regular, L_.tick_px, s.label) + sep;
    std::string title = panel.title;
    if (!pl.y_ticks.multiplier.empty()) title += (title.empty() ? "" : "  ") + pl.y_ticks.multiplier;
    const int title_w = fonts_.text_width(FontFace::regular, L_.label_px, title);
    if (title_w + legend_w + 2 * L_.gap <= r.width() || legend_w == 0)
      text(FontFace::regular, L_.label_px, title, static_cast<float>(r.x0), base, st_.text, Align::left);
    float x = static_cast<float>(r.x1) - legend_w + sep;
    x = std::max(x, static_cast<float>(r.x0));
    const float mid = base - static_cast<float>(std::lround(hm.ascent * 0.35));
    for (std::size_t k = 0; k < panel.series.size(); ++k) {
      const Series& s = panel.series[k];
      if (s.label.empty()) continue;
      if (s.markers) {
        out_.segment({x + swatch * 0.5f, mid}, {x + swatch * 0.5f, mid}, marker_diameter() * 1.3f, color(panel, k));
      } else {
        out_.segment({x, mid}, {x + swatch, mid}, L_.line_width * 1.3f, color(panel, k),
                     dashed(panel, k) ? static_cast<float>(6.0 * L_.scale) : 0.0f);
      }
      x += swatch + L_.gap;
      x += text(FontFace::regular, L_.tick_px, s.label, x, base, st_.text, Align::left) + sep;
    }

    if (!pl.has_data)
      text(FontFace::regular, L_.label_px, "no data in this window", (r.x0 + r.x1) * 0.5f,
           (r.y0 + r.y1) * 0.5f + hm.ascent * 0.35f, st_.text_muted, Align::center);
  }

  // ---- helpers ------------------------------------------------------------------------------

  /// The frame line's width, px.
  int frame_px() const { return std::max(1, static_cast<int>(std::lround(st_.frame_width * L_.scale))); }

  /// The frame of a plot area (a panel, the profile strip): just outside `r` so that it never
  /// hides a sample on the edge.
  void frame(const PixelRect& r) {
    const int w = frame_px();
    out_.fill_rect(r.x0 - w, r.y0 - w, r.x1 + w, r.y0, st_.frame);
    out_.fill_rect(r.x0 - w, r.y1, r.x1 + w, r.y1 + w, st_.frame);
    out_.fill_rect(r.x0 - w, r.y0, r.x0, r.y1, st_.frame);
    out_.fill_rect(r.x1, r.y0, r.x1 + w, r.y1, st_.frame);
  }

  /// Tick marks under the frame of `r`, one on the pixel column of each tick value.
  template <class XOf>
  void ticks_below(const PixelRect& r, const AxisTicks& ticks, XOf x_of) {
    const int w = frame_px();
    for (double v : ticks.values) {
      const int x = static_cast<int>(std::floor(x_of(v)));
      out_.fill_rect(x, r.y1 + w, x + w, r.y1 + w + L_.tick_len, st_.frame);
    }
  }

  /// The tick labels of a horizontal axis, each centred on x_of(value) and kept inside the image.
  template <class XOf>
  void axis_labels(const AxisTicks& ticks, XOf x_of, int baseline) {
    for (std::size_t i = 0; i < ticks.values.size(); ++i) {
      const float x = static_cast<float>(x_of(ticks.values[i]));
      const std::string& label = ticks.labels[i];
      const int w = fonts_.text_width(FontFace::regular, L_.tick_px, label);
      const float left = std::clamp(x - w * 0.5f, 1.0f, static_cast<float>(L_.width - w - 1));
      text(FontFace::regular, L_.tick_px, label, left, static_cast<float>(baseline), st_.text_muted, Align::left);
    }
  }

  /// A horizontal axis's title (with the ticks' multiplier, if any) centred under `r`.
  void axis_title(std::string title, const AxisTicks& ticks, const PixelRect& r, int baseline) {
    if (!ticks.multiplier.empty()) title += "  " + ticks.multiplier;
    text(FontFace::regular, L_.label_px, title, (r.x0 + r.x1) * 0.5f, static_cast<float>(baseline), st_.text,
         Align::center);
  }

  /// The title, else its part before " — " (name — description), else cut with an ellipsis.
  std::string fitted_title() {
    const int room = L_.width - 2 * L_.pad;
    auto fits = [&](const std::string& t) { return fonts_.text_width(FontFace::bold, L_.title_px, t) <= room; };
    if (fits(f_.title)) return f_.title;
    if (const auto dash = f_.title.find(" — "); dash != std::string::npos && fits(f_.title.substr(0, dash)))
      return f_.title.substr(0, dash);
    std::u32string cps = decode_utf8(f_.title);
    std::string cut;
    while (!cps.empty()) {
      cps.pop_back();
      cut.clear();
      for (char32_t c : cps) append_utf8(cut, c);
      if (fits(cut + "…")) return cut + "…";
    }
    return "";
  }

  static void append_utf8(std::string& out, char32_t c) {
    if (c < 0x80) {
      out += static_cast<char>(c);
    } else if (c < 0x800) {
      out += static_cast<char>(0xC0 | (c >> 6));
      out += static_cast<char>(0x80 | (c & 0x3F));
    } else if (c < 0x10000) {
      out += static_cast<char>(0xE0 | (c >> 12));
      out += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (c & 0x3F));
    } else {
      out += static_cast<char>(0xF0 | (c >> 18));
      out += static_cast<char>(0x80 | ((c >> 12) & 0x3F));
      out += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
      out += static_cast<char>(0x80 | (c & 0x3F));
    }
  }

  std::pair<float, float> span_px(const Interval& iv) const {
    const double a = std::max(L_.x_of(std::max(iv.t0, L_.t0)), -1.0);
    const double b = std::min(L_.x_of(std::min(iv.t1, L_.t1)), L_.width + 1.0);
    return {static_cast<float>(std::round(a)), static_cast<float>(std::round(b))};
  }

  Rgba color(const Panel& panel, std::size_t k) const {
    return st_.palette[static_cast<std::size_t>(series_color_index(panel, k, st_))];
  }
  bool dashed(const Panel& panel, std::size_t k) const { return panel.series[k].dashed || (st_.dash_odd_series && k % 2 == 1); }

  /// The label in [a, b) of the row, or its part before a colon ("motor 1: stuck" -> "motor 1"),
  /// or nothing, whichever fits.
  void fitted_label(const std::string& label, float a, float b, const PixelRect& row, const FontMetrics& m, Rgba c,
                    Align align = Align::center) {
    const float room = b - a - 2 * L_.gap;
    std::string s = label;
    int w = fonts_.text_width(FontFace::regular, L_.small_px, s);
    if (w > room && label.find(':') != std::string::npos) {
      s = label.substr(0, label.find(':'));
      w = fonts_.text_width(FontFace::regular, L_.small_px, s);
    }
    if (w > room || s.empty()) return;
    const float base = static_cast<float>(row.y0 + (row.height() + m.ascent - m.descent) / 2);
    const float x = align == Align::center ? (a + b) * 0.5f : a + L_.gap;
    text(FontFace::regular, L_.small_px, s, x, base, c, align);
  }

  void caption(const char* what, const PixelRect& row, const FontMetrics& m) {
    const int w = frame_px();
    const float base = static_cast<float>(row.y0 + std::min(row.height(), (m.line_height + 2)) / 2 + (m.ascent - m.descent) / 2);
    text(FontFace::regular, L_.small_px, what, static_cast<float>(row.x0 - w - L_.tick_len - L_.gap), base,
         st_.text_muted, Align::right);
  }

  /// Horizontal text on whole pixels; returns its width.
  float text(FontFace face, int px, const std::string& s, float x, float baseline, Rgba c, Align align) {
    const int w = fonts_.text_width(face, px, s);
    float pen = align == Align::left ? x : align == Align::center ? x - w * 0.5f : x - static_cast<float>(w);
    int ix = static_cast<int>(std::lround(pen));
    const int iy = static_cast<int>(std::lround(baseline));
    const float inv = 1.0f / FontAtlas::kSize;
    for (char32_t cp : decode_utf8(s)) {
      const Glyph& g = fonts_.glyph(face, px, cp);
      if (g.w > 0) {
        const float x0 = static_cast<float>(ix + g.left), y0 = static_cast<float>(iy - g.top);
        const float x1 = x0 + g.w, y1 = y0 + g.h;
        const float s0 = g.x * inv, t0 = g.y * inv, s1 = (g.x + g.w) * inv, t1 = (g.y + g.h) * inv;
        out_.glyph_quad({{x0, y0}, {x1, y0}, {x0, y1}, {x1, y1}}, {{s0, t0}, {s1, t0}, {s0, t1}, {s1, t1}}, c);
      }
      ix += g.advance;
    }
    return static_cast<float>(w);
  }

  /// Text reading upwards (rotated 90 degrees counter-clockwise): the baseline is the vertical
  /// line x = `baseline_x`, the text starts at `start_y` and runs towards smaller y.
  void text_up(int px, const std::string& s, float baseline_x, float start_y, Rgba c) {
    const int bx = static_cast<int>(std::lround(baseline_x));
    int iy = static_cast<int>(std::lround(start_y));
    const float inv = 1.0f / FontAtlas::kSize;
    for (char32_t cp : decode_utf8(s)) {
      const Glyph& g = fonts_.glyph(FontFace::regular, px, cp);
      if (g.w > 0) {
        // Glyph texel (i, j) lands on (bx - top + j, iy - left - i).
        const float xl = static_cast<float>(bx - g.top), xr = xl + g.h;
        const float yb = static_cast<float>(iy - g.left), yt = yb - g.w;
        const float s0 = g.x * inv, t0 = g.y * inv, s1 = (g.x + g.w) * inv, t1 = (g.y + g.h) * inv;
        out_.glyph_quad({{xl, yt}, {xr, yt}, {xl, yb}, {xr, yb}}, {{s1, t0}, {s1, t1}, {s0, t0}, {s0, t1}}, c);
      }
      iy -= g.advance;
    }
  }

  const Figure& f_;
  const FigureLayout& L_;
  const ThemeStyle& st_;
  FontAtlas& fonts_;
  DrawList& out_;
  std::vector<std::size_t> kept_;
  std::vector<PointF> points_;
  std::vector<bool> lit_;  // dots(): the plot's pixels that have one
};

}  // namespace

int series_color_index(const Panel& panel, std::size_t series, const ThemeStyle& style) {
  const int n = static_cast<int>(style.palette.size());
  int next = 0;
  for (std::size_t k = 0; k <= series; ++k) {
    const int c = panel.series[k].color;
    const int idx = c >= 0 ? c % n : next % n;
    if (k == series) return idx;
    next = idx + 1;
  }
  return 0;
}

void paint_figure(const Figure& figure, const FigureLayout& layout, const ThemeStyle& style, FontAtlas& fonts,
                  DrawList& out) {
  Painter(figure, layout, style, fonts, out).paint();
}

}  // namespace hstsim::render
