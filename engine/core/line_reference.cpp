#include "engine/core/line_reference.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>

namespace hstsim {

namespace {

/// Caps shorter than this [m] are folded into a neighbour (the lower cap holds over both): a
/// station a hair before a limit change would otherwise leave a block with no room for any speed.
constexpr double kMinBlock = 1.0e-3;

/// One stretch of a run with one cap and one cruise level.
struct Block {
  double from = 0.0;   // m
  double to = 0.0;     // m
  double cap = 0.0;    // m/s
  double level = 0.0;  // m/s, cruise speed, in (0, cap]
};

/// The levels of one run (stop to stop): a rise from a lower neighbour (the departure's 0 for the
/// first block) lies inside the block at its start, a fall to a lower neighbour (the arrival's 0
/// for the last) inside it at its end; the rest is cruise.
class RunPlanner {
 public:
  RunPlanner(std::vector<Block> blocks, const DrivingSpec& d, int sweeps_before_merging)
      : b_(std::move(blocks)), d_(d) {
    for (Block& b : b_) b.level = b.cap;
    solve(sweeps_before_merging);
  }

  const std::vector<Block>& blocks() const { return b_; }

  double left(std::size_t i) const { return i == 0 ? 0.0 : b_[i - 1].level; }
  double right(std::size_t i) const { return i + 1 == b_.size() ? 0.0 : b_[i + 1].level; }
  double rise(double from, double to) const { return transition_duration(to - from, d_.max_acceleration, d_.max_jerk); }
  double fall(double from, double to) const { return transition_duration(from - to, d_.max_deceleration, d_.max_jerk); }

  /// The length [m] block i needs for its transitions at level c.
  double need(std::size_t i, double c) const {
    double n = 0.0;
    const double l = left(i), r = right(i);
    if (c > l) n += 0.5 * (l + c) * rise(l, c);
    if (c > r) n += 0.5 * (c + r) * fall(c, r);
    return n;
  }
  bool fits(std::size_t i) const { return need(i, b_[i].level) <= b_[i].to - b_[i].from; }

 private:
  // The highest level in (0, level] whose transitions fit (need() grows with c).
  double highest_fitting(std::size_t i) const {
    const double len = b_[i].to - b_[i].from;
    double lo = 0.0, hi = b_[i].level;
    for (int k = 0; k < 200 && hi - lo > 1e-13 * hi; ++k) {
      const double mid = 0.5 * (lo + hi);
      (need(i, mid) <= len ? lo : hi) = mid;
    }
    return lo;
  }

  // Lowering a block can make a higher neighbour's fall to it longer; levels only go down, so
  // sweeps settle. Two short neighbours can trade ever smaller reductions: after a bounded number
  // of sweeps, such a block is merged with its higher neighbour (one level over both), which
  // removes the transition between them; merges are finite, so this ends.
  void solve(int max_sweeps) {
    int sweeps = 0;
    for (;;) {
      bool changed = false;
      for (std::size_t i = 0; i < b_.size(); ++i) {
        if (fits(i)) continue;
        b_[i].level = highest_fitting(i);
        changed = true;
      }
      if (!changed) break;
      if (++sweeps < max_sweeps) continue;
      for (std::size_t i = 0; i < b_.size(); ++i) {
        if (fits(i)) continue;
        const bool take_right = i + 1 < b_.size() && (i == 0 || right(i) >= left(i));
        const std::size_t j = take_right ? i : i - 1;  // merge j and j + 1
        b_[j].to = b_[j + 1].to;
        b_[j].cap = std::min(b_[j].cap, b_[j + 1].cap);
        b_[j].level = std::min(b_[j].level, b_[j + 1].level);
        b_.erase(b_.begin() + static_cast<std::ptrdiff_t>(j) + 1);
        break;
      }
      sweeps = 0;
    }
  }

  std::vector<Block> b_;
  const DrivingSpec& d_;
};

/// The caps of [from, to), clipped, with slivers folded into their lower neighbour.
std::vector<Block> run_blocks(const std::vector<SpeedCap>& caps, double from, double to) {
  std::vector<Block> out;
  for (const SpeedCap& c : caps) {
    const double lo = std::max(from, c.from), hi = std::min(to, c.to);
    if (hi > lo) out.push_back({lo, hi, c.limit, 0.0});
  }
  for (std::size_t i = 0; i < out.size() && out.size() > 1;) {
    if (out[i].to - out[i].from >= kMinBlock) {
      ++i;
      continue;
    }
    // Into the neighbour with the lower cap (the sliver's cap holds over the merged block).
    const bool into_prev = i > 0 && (i + 1 == out.size() || out[i - 1].cap <= out[i + 1].cap);
    const std::size_t keep = into_prev ? i - 1 : i + 1;
    out[keep].from = std::min(out[keep].from, out[i].from);
    out[keep].to = std::max(out[keep].to, out[i].to);
    out[keep].cap = std::min(out[keep].cap, out[i].cap);
    out.erase(out.begin() + static_cast<std::ptrdiff_t>(i));
    if (into_prev) --i;
  }
  // Neighbours with equal caps are one block.
  std::vector<Block> merged;
  for (const Block& b : out) {
    if (!merged.empty() && merged.back().cap == b.cap) {
      merged.back().to = b.to;
    } else {
      merged.push_back(b);
    }
  }
  return merged;
}

}  // namespace

double transition_duration(double dv, double max_acceleration, double max_jerk) {
  const double m = std::abs(dv);
  return std::max(2.0 * m / max_acceleration, std::sqrt(2.0 * std::numbers::pi * m / max_jerk));
}

std::vector<SpeedCap> head_speed_caps(const LineSpec& line, double train_length) {
  const std::vector<LineSection>& s = line.sections;
  const double end = s.back().to;
  // The set of sections under the train changes only where the head reaches a section's start or
  // the tail leaves its end (head at to + length).
  std::vector<double> cuts;
  for (const LineSection& sec : s) {
    cuts.push_back(sec.from);
    cuts.push_back(sec.to);
    if (sec.to + train_length < end) cuts.push_back(sec.to + train_length);
  }
  std::sort(cuts.begin(), cuts.end());
  cuts.erase(std::unique(cuts.begin(), cuts.end()), cuts.end());
  std::vector<SpeedCap> out;
  for (std::size_t k = 0; k + 1 < cuts.size(); ++k) {
    const double mid = 0.5 * (cuts[k] + cuts[k + 1]);
    // The section under the head, then back over the train.
    auto it = std::upper_bound(s.begin(), s.end(), mid, [](double x, const LineSection& sec) { return x < sec.from; });
    double limit = std::numeric_limits<double>::infinity();
    for (auto j = it; j != s.begin();) {
      --j;
      if (!(j->to > mid - train_length)) break;
      limit = std::min(limit, j->speed_limit);
    }
    limit -= line.driving.speed_margin;
    if (!out.empty() && out.back().limit == limit) {
      out.back().to = cuts[k + 1];
    } else {
      out.push_back({cuts[k], cuts[k + 1], limit});
    }
  }
  return out;
}

PlannedReference plan_reference(const std::vector<SpeedCap>& caps, const std::vector<LineStation>& stations,
                                const DrivingSpec& driving, int sweeps_before_merging) {
  PlannedReference out;
  out.reference.x0 = stations.front().position;
  double t = stations.front().dwell;
  out.arrivals.push_back(0.0);
  out.departures.push_back(t);
  std::vector<ReferenceTransition>& tr = out.reference.transitions;
  for (std::size_t k = 0; k + 1 < stations.size(); ++k) {
    const RunPlanner run(run_blocks(caps, stations[k].position, stations[k + 1].position), driving,
                         sweeps_before_merging);
    const std::vector<Block>& b = run.blocks();
    for (std::size_t i = 0; i < b.size(); ++i) {
      const double c = b[i].level, l = run.left(i), r = run.right(i);
      assert(c > 0.0);
      if (c > l) {
        const double T = run.rise(l, c);
        tr.push_back({t, t + T, l, c});
        t += T;
      }
      const double cruise = std::max(0.0, (b[i].to - b[i].from) - run.need(i, c));
      t += cruise / c;
      if (c > r) {
        const double T = run.fall(c, r);
        tr.push_back({t, t + T, c, r});
        t += T;
      }
    }
    out.arrivals.push_back(t);
    if (k + 2 < stations.size()) {
      t += stations[k + 1].dwell;
      out.departures.push_back(t);
    } else {
      out.departures.push_back(std::numeric_limits<double>::infinity());
    }
  }
  return out;
}

}  // namespace hstsim
