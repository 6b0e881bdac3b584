#include "server/study/campaign_table.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>

#include "server/study/results_file.hpp"
#include "server/study/results_table.hpp"

namespace hstsim::study {

const std::vector<std::string>& summary_metrics() {
  static const std::vector<std::string> m = {"max_abs_e_after_100s", "final_abs_e", "rms_e", "max_abs_F",
                                             "energy_drawn_kwh", "energy_returned_kwh", "energy_net_kwh_per_km",
                                             "max_abs_jerk", "rms_jerk", "worst_delay_s", "worst_stop_error_m"};
  return m;
}

bool worse_than(const ControllerRows::Ran& a, const ControllerRows::Ran& b) {
  if (a.diverged != b.diverged) return a.diverged;
  if (a.diverged && a.diverged_at != b.diverged_at) return a.diverged_at < b.diverged_at;
  // A figure a run does not have (a worst delay without stops) ranks below every real one.
  if (!a.diverged && std::isnan(a.rank) != std::isnan(b.rank)) return !std::isnan(a.rank);
  if (!a.diverged && a.rank != b.rank) return a.rank > b.rank;
  return a.sample < b.sample;
}

double percentile_of_sorted(const std::vector<double>& v, double p) {
  const double h = static_cast<double>(v.size() - 1) * p;
  const auto lo = static_cast<std::size_t>(std::floor(h));
  if (lo + 1 >= v.size()) return v.back();
  return v[lo] + (h - static_cast<double>(lo)) * (v[lo + 1] - v[lo]);
}

namespace {

double number(const std::string& s, const std::string& what) {
  double v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size()) throw std::runtime_error(what + ": \"" + s + "\" is not a number");
  return v;
}

std::size_t column(const std::vector<std::string>& header, const std::string& name) {
  const auto it = std::find(header.begin(), header.end(), name);
  if (it == header.end()) throw std::runtime_error("results.csv has no column " + name);
  return static_cast<std::size_t>(it - header.begin());
}

/// Keeps the `k` worst entries of `worst`, in order, with `r` considered.
void keep_worst(std::vector<ControllerRows::Ran>& worst, const ControllerRows::Ran& r, std::size_t k) {
  if (k == 0) return;
  if (worst.size() == k && !worse_than(r, worst.back())) return;
  worst.insert(std::upper_bound(worst.begin(), worst.end(), r, worse_than), r);
  if (worst.size() > k) worst.pop_back();
}

}  // namespace

std::vector<ControllerRows> read_campaign_table(const Campaign& campaign, const std::string& path) {
  ResultsReader in(path);
  const std::vector<std::string> columns = campaign.columns();
  if (in.header() != results_header(columns)) throw std::runtime_error(path + ": its columns are not this campaign's");
  const std::vector<std::string> header = split_csv_line(in.header());
  const std::size_t c_controller = column(header, "controller"), c_status = column(header, "status");
  const std::size_t c_rank = column(header, campaign.spec().rank_by), c_div = column(header, "diverged_at");
  std::vector<std::size_t> c_metric;
  for (const std::string& m : summary_metrics()) c_metric.push_back(column(header, m));

  const std::size_t worst_count = static_cast<std::size_t>(std::max(0, campaign.spec().worst));
  std::vector<ControllerRows> out;
  std::string line;
  while (in.next(line)) {
    const std::vector<std::string> f = split_csv_line(line);
    if (f.size() != header.size()) throw std::runtime_error(path + ": a row has " + std::to_string(f.size()) + " fields, not " + std::to_string(header.size()));
    std::uint64_t sample = 0;
    row_sample(line, sample);
    auto it = std::find_if(out.begin(), out.end(), [&](const ControllerRows& c) { return c.name == f[c_controller]; });
    if (it == out.end()) {
      out.push_back({});
      it = out.end() - 1;
      it->name = f[c_controller];
      it->metric.resize(c_metric.size());
      it->drawn.resize(columns.size());
      // At most one row per sample: no doubling beyond what the table holds.
      for (auto& m : it->metric) m.reserve(campaign.total());
      for (auto& d : it->drawn) d.reserve(campaign.total());
      it->rank.reserve(campaign.total());
    }
    ControllerRows& c = *it;
    ++c.count;
    const std::string& status = f[c_status];
    const std::string where = path + " sample " + std::to_string(sample);
    if (status == "finished" || status == "diverged") {
      const double rank = number(f[c_rank], where);
      const bool diverged = status == "diverged";
      keep_worst(c.worst, {sample, diverged, diverged ? number(f[c_div], where) : 0.0, rank}, worst_count);
      if (diverged) {
        ++c.diverged;
        continue;
      }
      ++c.finished;
      for (std::size_t m = 0; m < c_metric.size(); ++m) c.metric[m].push_back(number(f[c_metric[m]], where));
      c.rank.push_back(rank);
      for (std::size_t k = 0; k < columns.size(); ++k) {
        const std::string& v = f[1 + k];
        const Distribution& d = campaign.distribution(k);
        if (d.kind == DistKind::choice && !d.numeric()) {
          double index = -1;
          for (std::size_t i = 0; i < d.choices.size(); ++i) {
            const nlohmann::json& ch = d.choices[i];
            const std::string text = ch.is_string() ? ch.get<std::string>() : ch.dump();
            if (text == v) index = static_cast<double>(i);
          }
          c.drawn[k].push_back(index);
        } else {
          c.drawn[k].push_back(number(v, where));
        }
      }
    } else if (status == "invalid") {
      ++c.invalid;
    } else {
      ++c.error;
    }
  }
  if (in.truncated()) throw std::runtime_error(path + ": its last row is cut short");
  return out;
}

}  // namespace hstsim::study
