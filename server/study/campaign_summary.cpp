#include "server/study/campaign_summary.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "server/study/sample_runner.hpp"

namespace hstsim::study {

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

/// A controller's name made safe as a directory name.
std::string file_safe(const std::string& s) {
  std::string o;
  for (char c : s) o += (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-') ? c : '_';
  return o.empty() ? "controller" : o;
}

json percentiles(std::vector<double> v) {
  // A run without a line has no stops: its worst delay is NaN, and not a value to rank.
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return std::isnan(x); }), v.end());
  if (v.empty()) return {{"p5", nullptr}, {"p50", nullptr}, {"p95", nullptr}, {"max", nullptr}};
  std::sort(v.begin(), v.end());
  return {{"p5", percentile_of_sorted(v, 0.05)},
          {"p50", percentile_of_sorted(v, 0.50)},
          {"p95", percentile_of_sorted(v, 0.95)},
          {"max", v.back()}};
}

}  // namespace

std::vector<WorstSample> select_worst(const Campaign& campaign, const std::vector<ControllerRows>& table) {
  std::vector<WorstSample> out;
  const int k = campaign.spec().worst;
  const int width = static_cast<int>(std::to_string(std::max(1, k)).size());
  for (const ControllerRows& c : table) {
    const std::vector<ControllerRows::Ran>& ran = c.worst;  // already the worst, in order
    const std::size_t n = std::min(ran.size(), static_cast<std::size_t>(k));
    for (std::size_t i = 0; i < n; ++i) {
      WorstSample w;
      w.controller = c.name;
      w.rank = static_cast<int>(i) + 1;
      w.sample = ran[i].sample;
      w.diverged = ran[i].diverged;
      w.value = ran[i].rank;
      std::string r = std::to_string(w.rank);
      r.insert(0, static_cast<std::size_t>(std::max(0, width - static_cast<int>(r.size()))), '0');
      w.file = "worst/" + file_safe(c.name) + "/" + r + "-sample" + std::to_string(w.sample) + ".json";
      out.push_back(std::move(w));
    }
  }
  return out;
}

void write_worst_files(const Campaign& campaign, const std::string& dir, const std::vector<WorstSample>& worst) {
  std::error_code ec;
  fs::remove_all(fs::path(dir) / "worst", ec);
  for (const WorstSample& w : worst) {
    const fs::path file = fs::path(dir) / w.file;
    fs::create_directories(file.parent_path(), ec);
    if (ec) throw std::runtime_error("cannot create " + file.parent_path().string() + ": " + ec.message());
    std::ofstream out(file, std::ios::binary);
    out << sample_scenario_file(campaign, w.sample, w.controller).dump(2) << "\n";
    if (!out) throw std::runtime_error("cannot write " + file.string());
  }
}

json summary_to_json(const Campaign& campaign, const std::vector<ControllerRows>& table,
                     const std::vector<WorstSample>& worst) {
  json controllers = json::object();
  for (const ControllerRows& c : table) {
    json s = {{"count", c.count}, {"finished", c.finished}, {"diverged", c.diverged}, {"invalid", c.invalid}, {"error", c.error}};
    for (std::size_t m = 0; m < summary_metrics().size(); ++m) s[summary_metrics()[m]] = percentiles(c.metric[m]);
    json w = json::array();
    for (const WorstSample& x : worst)
      if (x.controller == c.name)
        w.push_back({{"rank", x.rank}, {"sample", x.sample}, {"status", x.diverged ? "diverged" : "finished"},
                     {campaign.spec().rank_by, x.value}, {"file", x.file}});
    s["worst"] = w;
    controllers[c.name] = s;
  }
  return {{"samples", campaign.total()},
          {"seed", campaign.spec().seed},
          {"rank_by", campaign.spec().rank_by},
          {"percentiles", "over the finished rows: linear between order statistics, h = (n-1) p (Hyndman-Fan 7, numpy's default)"},
          {"controllers", controllers}};
}

}  // namespace hstsim::study
