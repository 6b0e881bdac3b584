#pragma once
// The live run's history, bounded whatever the run's length: the last `recent_capacity` samples
// at full history rate (100 Hz of simulated time by default: 10 minutes), plus an overview of
// the whole run in at most `overview_capacity` buckets that keep each channel's min and max, so
// that no peak is lost. When the overview fills, adjacent buckets merge and its resolution halves.
// Not thread-safe: SimRunner guards it.

#include <array>
#include <cstddef>
#include <vector>

#include "engine/core/simulation.hpp"

namespace hstsim::runtime {

/// Columns of LightSample channels, all of the same length.
struct HistoryColumns {
  std::array<std::vector<double>, LightSample::kChannels> c;
  int xi = 0;               // xi channels the run fills: c[0 .. LightSample::channels(xi)) hold data
  bool envelope = false;    // true: pairs of (min, max) points per bucket, not raw samples
  double resolution = 0.0;  // s of simulated time per raw sample or per bucket
  std::size_t size() const { return c[0].size(); }
};

class HistoryStore {
 public:
  struct Options {
    std::size_t recent_capacity = 60000;   // samples (10 min at 100 Hz)
    std::size_t overview_capacity = 16384; // buckets
    double interval = 0.01;                // s between samples appended (the caller's rate)
  };

  HistoryStore() : HistoryStore(Options{}) {}
  explicit HistoryStore(Options options);

  void clear();
  /// Appends a sample; times must not decrease.
  void append(const LightSample& s);
  /// Replaces the newest sample with one of the same instant (a command applied there changed
  /// its outputs). The overview keeps both values, the one before the command and the one after.
  void replace_last(const LightSample& s);

  /// Samples with t0 <= t <= t1: raw from the recent window when it covers t0, else the
  /// overview's envelope; either way decimated to at most max_points by per-bucket min/max.
  HistoryColumns query(double t0, double t1, std::size_t max_points) const;

  std::size_t size() const { return recent_size_; }
  double first_time() const;  // s, of the whole run (NaN when empty)
  double last_time() const;
  /// Bytes held, including reserved capacity: the bound documented in the README.
  std::size_t memory_bytes() const;
  const Options& options() const { return opt_; }

 private:
  struct Bucket {
    double t_first = 0.0, t_last = 0.0;
    std::array<double, LightSample::kChannels> lo{}, hi{};
  };
  const LightSample& recent_at(std::size_t i) const;  // i = 0 oldest
  void add_to_overview(const LightSample& s);
  /// Full: merges neighbours, halving the resolution of the whole overview.
  void halve_overview();
  HistoryColumns query_recent(double t0, double t1, std::size_t max_points) const;
  HistoryColumns query_overview(double t0, double t1, std::size_t max_points) const;

  Options opt_;
  std::vector<LightSample> recent_;  // ring
  std::size_t recent_head_ = 0;      // index of the oldest
  std::size_t recent_size_ = 0;
  std::vector<Bucket> overview_;
  double bucket_width_;
  double run_first_ = 0.0;
  bool empty_ = true;
};

}  // namespace hstsim::runtime
