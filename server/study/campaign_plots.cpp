#include "server/study/campaign_plots.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <stdexcept>

#include "server/render/axis_ticks.hpp"

namespace hstsim::study {

namespace fs = std::filesystem;
using render::Figure;
using render::Panel;
using render::Series;

MetricAxis metric_axis(const std::string& m) {
  if (m == "max_abs_e_after_100s") return {"max |e| after 100 s [mm]", 1e3};
  if (m == "max_abs_e") return {"max |e| [mm]", 1e3};
  if (m == "final_abs_e") return {"final |e| [mm]", 1e3};
  if (m == "rms_e") return {"RMS e [mm]", 1e3};
  if (m == "max_abs_ev") return {"max |e_v| [m/s]", 1.0};
  if (m == "max_abs_F") return {"max |F| [kN]", 1e-3};
  if (m == "chattering_hz") return {"sign changes of ν₀ [1/s]", 1.0};
  if (m == "sim_time") return {"simulated time [s]", 1.0};
  if (m == "energy_drawn_kwh") return {"energy drawn [kWh]", 1.0};
  if (m == "energy_net_kwh_per_km") return {"net energy [kWh/km]", 1.0};
  if (m == "max_abs_jerk") return {"max |jerk| [m/s³]", 1.0};
  if (m == "rms_jerk") return {"RMS jerk [m/s³]", 1.0};
  if (m == "worst_delay_s") return {"worst delay [s]", 1.0};
  if (m == "worst_stop_error_m") return {"worst stopping error [m]", 1.0};
  return {m, 1.0};
}

namespace {

std::string file_safe(const std::string& s) {
  std::string o;
  for (char c : s) o += (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.') ? c : '_';
  return o;
}

/// Round limits around the finite values of several series' horizontal coordinates.
void x_limits(const std::vector<const std::vector<double>*>& columns, double& lo, double& hi) {
  lo = INFINITY;
  hi = -INFINITY;
  for (const auto* c : columns)
    for (double v : *c)
      if (std::isfinite(v)) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
  render::round_limits(lo, hi, 8);
}

std::string headline(const Campaign& c) {
  const std::string name = c.base().value("name", std::string("scenario"));
  return name + ": " + std::to_string(c.total()) + " samples, seed " + std::to_string(c.spec().seed);
}

std::string legend(const ControllerRows& c) {
  std::string s = c.name + " (" + std::to_string(c.finished) + " finished";
  if (c.diverged) s += ", " + std::to_string(c.diverged) + " diverged";
  if (c.invalid) s += ", " + std::to_string(c.invalid) + " invalid";
  if (c.error) s += ", " + std::to_string(c.error) + " failed";
  return s + ")";
}

}  // namespace

Figure ecdf_figure_of(const std::string& title, const std::string& metric, const std::string& what,
                     const std::vector<EcdfCurve>& curves) {
  const MetricAxis axis = metric_axis(metric);
  Figure f;
  f.title = title;
  f.x_label = axis.title;
  Panel p;
  p.title = "empirical distribution of " + axis.title.substr(0, axis.title.find(" [")) + " (" + what + ")";
  p.y_label = "fraction of runs ≤ x";
  p.y_min = 0.0;
  p.y_max = 1.0;
  std::vector<std::vector<double>> sorted;
  for (const EcdfCurve& c : curves) {
    std::vector<double> v = c.values;
    for (double& x : v) x *= axis.scale;
    std::sort(v.begin(), v.end());
    sorted.push_back(std::move(v));
  }
  std::vector<const std::vector<double>*> cols;
  for (const auto& v : sorted) cols.push_back(&v);
  x_limits(cols, f.t0, f.t1);
  // Sizes (errors, forces) start at zero when that costs little room.
  bool non_negative = true;
  for (const auto& v : sorted) non_negative = non_negative && (v.empty() || v.front() >= 0);
  if (non_negative && f.t0 < 0.5 * f.t1) f.t0 = 0.0;
  for (std::size_t k = 0; k < curves.size(); ++k) {
    const std::vector<double>& v = sorted[k];
    Series s;
    s.label = curves[k].label;
    s.color = static_cast<int>(k);
    const double n = static_cast<double>(v.size());
    if (!v.empty()) {
      s.t.push_back(f.t0);
      s.v.push_back(0.0);
    }
    for (std::size_t i = 0; i < v.size(); ++i) {
      s.t.push_back(v[i]);
      s.v.push_back(static_cast<double>(i) / n);
      s.t.push_back(v[i]);
      s.v.push_back(static_cast<double>(i + 1) / n);
    }
    if (!v.empty()) {
      s.t.push_back(std::max(f.t1, v.back()));
      s.v.push_back(1.0);
    }
    p.series.push_back(std::move(s));
  }
  f.panels.push_back(std::move(p));
  return f;
}

Figure ecdf_figure(const Campaign& campaign, const std::vector<ControllerRows>& table) {
  std::vector<EcdfCurve> curves;
  for (const ControllerRows& c : table) curves.push_back({legend(c), c.rank});
  return ecdf_figure_of(headline(campaign), campaign.spec().rank_by, "finished runs", curves);
}

Figure scatter_figure(const Campaign& campaign, const std::vector<ControllerRows>& table, std::size_t vary) {
  const MetricAxis axis = metric_axis(campaign.spec().rank_by);
  const Distribution& d = campaign.distribution(vary);
  const std::string column = campaign.columns()[vary];
  Figure f;
  f.title = headline(campaign);
  f.x_label = column;
  const VarySpec& v = campaign.spec().vary[vary];
  if (!v.name.empty()) {
    f.x_label += ":";
    for (const std::string& p : v.paths) f.x_label += " " + p;
  }
  if (d.kind == DistKind::choice && !d.numeric()) {
    std::string legend_text;
    for (std::size_t i = 0; i < d.choices.size(); ++i)
      legend_text += (i ? ", " : "") + std::to_string(i) + " = " +
                     (d.choices[i].is_string() ? d.choices[i].get<std::string>() : d.choices[i].dump());
    f.x_label += " (" + legend_text + ")";
  }
  Panel p;
  p.title = axis.title.substr(0, axis.title.find(" [")) + " against " + column + " (finished runs)";
  p.y_label = axis.title;
  std::vector<const std::vector<double>*> cols;
  for (const ControllerRows& c : table) cols.push_back(&c.drawn[vary]);
  x_limits(cols, f.t0, f.t1);
  for (std::size_t k = 0; k < table.size(); ++k) {
    const ControllerRows& c = table[k];
    std::vector<std::size_t> order(c.rank.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return c.drawn[vary][a] < c.drawn[vary][b]; });
    Series s;
    s.label = legend(c);
    s.color = static_cast<int>(k);
    s.markers = true;
    for (std::size_t i : order) {
      s.t.push_back(c.drawn[vary][i]);
      s.v.push_back(c.rank[i] * axis.scale);
    }
    p.series.push_back(std::move(s));
  }
  f.panels.push_back(std::move(p));
  return f;
}

std::vector<std::string> plot_files(const Campaign& campaign) {
  const std::string metric = file_safe(campaign.spec().rank_by);
  std::vector<std::string> files = {"plots/ecdf-" + metric + ".png"};
  for (const std::string& c : campaign.columns()) files.push_back("plots/" + file_safe(c) + "-vs-" + metric + ".png");
  return files;
}

void write_campaign_plots(const Campaign& campaign, const std::vector<ControllerRows>& table, const std::string& dir,
                          render::Renderer& renderer) {
  const std::vector<std::string> files = plot_files(campaign);
  std::error_code ec;
  fs::create_directories(fs::path(dir) / "plots", ec);
  if (ec) throw std::runtime_error("cannot create " + (fs::path(dir) / "plots").string() + ": " + ec.message());
  const render::RenderOptions options;
  for (std::size_t i = 0; i < files.size(); ++i) {
    const Figure figure = i == 0 ? ecdf_figure(campaign, table) : scatter_figure(campaign, table, i - 1);
    const std::vector<std::uint8_t> png = renderer.render_png(figure, options);
    const fs::path file = fs::path(dir) / files[i];
    std::ofstream out(file, std::ios::binary);
    out.write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
    if (!out) throw std::runtime_error("cannot write " + file.string());
  }
}

CampaignPlotter campaign_plotter(std::function<render::Renderer*()> renderer) {
  return [renderer = std::move(renderer)](const Campaign& campaign, const std::vector<ControllerRows>& table,
                                          const std::string& dir) {
    render::Renderer* r = renderer ? renderer() : nullptr;
    if (!r) throw std::runtime_error("no off-screen renderer");
    write_campaign_plots(campaign, table, dir, *r);
  };
}

}  // namespace hstsim::study
