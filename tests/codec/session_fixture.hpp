#pragma once
// Sessions of one run and of several for the wire-format tests, built by hand (no simulation):
// a SessionInfo of the given run names, its snapshot, a stream batch and histories of it, with
// values that tell the runs and the rows apart.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/runtime/sim_runner.hpp"

namespace hstsim::codec::testing_session {

/// A load of the runs `names` ({""}: a single run; else a comparison) as epoch `epoch`.
inline std::shared_ptr<const runtime::SessionInfo> session(const std::vector<std::string>& names, std::uint64_t epoch) {
  auto info = std::make_shared<runtime::SessionInfo>();
  info->epoch = epoch;
  info->scenario.name = "wire";
  info->scenario.controller.failure_compensation = true;
  info->scenario.controller.basis.assign(2, {});
  if (!(names.size() == 1 && names[0].empty()))
    for (const std::string& n : names) info->compare.push_back({n, info->scenario});
  return info;
}

/// A value no two (run, channel, row) share.
inline double value(std::size_t run, int channel, std::size_t row) {
  return 1000.0 * static_cast<double>(run + 1) + 10.0 * channel + 0.1 * static_cast<double>(row) + 1.0 / 3.0;
}

inline runtime::Snapshot snapshot(const std::shared_ptr<const runtime::SessionInfo>& info) {
  runtime::Snapshot s;
  s.t = 12.5;
  s.session = info;
  s.scenario = info->scenario.name;
  for (std::size_t k = 0; k < info->size(); ++k) {
    runtime::RunView& v = s.runs.emplace_back();
    v.name = info->name(k);
    v.controller = info->run_scenario(k).controller;
    v.steps = 100 + k;
  }
  return s;
}

inline std::vector<LightSample> rows(std::size_t run, std::size_t n) {
  std::vector<LightSample> out(n);
  for (std::size_t i = 0; i < n; ++i)
    for (int c = 0; c < LightSample::kChannels; ++c) out[i].c[c] = c == LightSample::t ? 0.01 * static_cast<double>(i) : value(run, c, i);
  return out;
}

/// A batch of `n` rows of every run of `info`.
inline runtime::StreamBatch batch(const std::shared_ptr<const runtime::SessionInfo>& info, std::size_t n) {
  runtime::StreamBatch b;
  b.seq = 42;
  b.skipped = 3;
  b.session = info;
  b.xi = xi_size(info->run_scenario(0).controller);
  b.samples = rows(0, n);
  for (std::size_t k = 1; k < info->size(); ++k) {
    b.run_names.push_back(info->name(k));
    b.runs.push_back(rows(k, n));
  }
  if (info->compared()) b.primary = info->name(0);
  return b;
}

/// Histories of every run of `info`, run k with `points[k]` rows.
inline runtime::SessionHistories histories(const std::shared_ptr<const runtime::SessionInfo>& info,
                                           const std::vector<std::size_t>& points) {
  runtime::SessionHistories h{info, {}};
  for (std::size_t k = 0; k < info->size(); ++k) {
    runtime::RunHistory& r = h.runs.emplace_back();
    r.name = info->name(k);
    r.columns.xi = xi_size(info->run_scenario(k).controller);
    r.columns.resolution = 0.01;
    for (const LightSample& s : rows(k, points.at(k)))
      for (int c = 0; c < LightSample::channels(r.columns.xi); ++c) r.columns.c[c].push_back(s.c[c]);
  }
  return h;
}

}  // namespace hstsim::codec::testing_session
