#include "engine/runtime/history_store.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace hstsim::runtime {

namespace {
constexpr int K = LightSample::kChannels;

/// Appends the min and max of each channel over samples [first, last) as two points: the first at
/// the bucket's first time, the second at its last.
template <class Get>
void push_envelope(HistoryColumns& out, std::size_t first, std::size_t last, Get&& get) {
  std::array<double, K> lo, hi;
  lo.fill(std::numeric_limits<double>::infinity());
  hi.fill(-std::numeric_limits<double>::infinity());
  for (std::size_t i = first; i < last; ++i) {
    const auto& c = get(i);
    for (int k = 0; k < K; ++k) {
      lo[k] = std::min(lo[k], c[k]);
      hi[k] = std::max(hi[k], c[k]);
    }
  }
  lo[LightSample::t] = get(first)[LightSample::t];
  hi[LightSample::t] = get(last - 1)[LightSample::t];
  for (int k = 0; k < K; ++k) {
    out.c[k].push_back(lo[k]);
    out.c[k].push_back(hi[k]);
  }
}

}  // namespace

HistoryStore::HistoryStore(Options options) : opt_(options), bucket_width_(options.interval) {
  // Reserved, not filled: the pages become resident as the run records into them, so that a
  // session that has not run (one of many on a server) costs kilobytes, not the whole window.
  recent_.reserve(opt_.recent_capacity);
  overview_.reserve(opt_.overview_capacity);
}

void HistoryStore::clear() {
  recent_head_ = recent_size_ = 0;
  overview_.clear();
  bucket_width_ = opt_.interval;
  empty_ = true;
}

const LightSample& HistoryStore::recent_at(std::size_t i) const {
  return recent_[(recent_head_ + i) % recent_.size()];
}

void HistoryStore::append(const LightSample& s) {
  if (empty_) {
    run_first_ = s.c[LightSample::t];
    empty_ = false;
    // A copy holds only what it was copied with: the whole window again, in one piece.
    recent_.reserve(opt_.recent_capacity);
    overview_.reserve(opt_.overview_capacity);
  }
  if (recent_size_ < opt_.recent_capacity) {
    // Not full yet: the head is still at 0, so the next place is recent_size_.
    if (recent_size_ < recent_.size()) recent_[recent_size_] = s;
    else recent_.push_back(s);
    ++recent_size_;
  } else {
    recent_[recent_head_] = s;
    recent_head_ = (recent_head_ + 1) % recent_.size();
  }
  add_to_overview(s);
}

void HistoryStore::replace_last(const LightSample& s) {
  if (recent_size_ == 0) {
    append(s);
    return;
  }
  recent_[(recent_head_ + recent_size_ - 1) % recent_.size()] = s;
  add_to_overview(s);  // same instant: lands in the newest bucket
}

void HistoryStore::add_to_overview(const LightSample& s) {
  const double t = s.c[LightSample::t];
  if (!overview_.empty() && t < overview_.back().t_first + bucket_width_) {
    Bucket& b = overview_.back();
    b.t_last = t;
    for (int k = 0; k < K; ++k) {
      b.lo[k] = std::min(b.lo[k], s.c[k]);
      b.hi[k] = std::max(b.hi[k], s.c[k]);
    }
    return;
  }
  if (overview_.size() == opt_.overview_capacity) halve_overview();
  Bucket b;
  b.t_first = b.t_last = t;
  b.lo = b.hi = s.c;
  overview_.push_back(b);
}

void HistoryStore::halve_overview() {
  std::size_t j = 0;
  for (std::size_t i = 0; i < overview_.size(); i += 2, ++j) {
    Bucket merged = overview_[i];
    if (i + 1 < overview_.size()) {
      const Bucket& n = overview_[i + 1];
      merged.t_last = n.t_last;
      for (int k = 0; k < K; ++k) {
        merged.lo[k] = std::min(merged.lo[k], n.lo[k]);
        merged.hi[k] = std::max(merged.hi[k], n.hi[k]);
      }
    }
    overview_[j] = merged;
  }
  overview_.resize(j);
  bucket_width_ *= 2.0;
}

double HistoryStore::first_time() const { return empty_ ? std::nan("") : run_first_; }
double HistoryStore::last_time() const {
  return recent_size_ ? recent_at(recent_size_ - 1).c[LightSample::t] : std::nan("");
}

std::size_t HistoryStore::memory_bytes() const {
  return recent_.capacity() * sizeof(LightSample) + overview_.capacity() * sizeof(Bucket) + sizeof(*this);
}

HistoryColumns HistoryStore::query(double t0, double t1, std::size_t max_points) const {
  if (recent_size_ == 0 || !(t1 >= t0)) return {};
  max_points = std::max<std::size_t>(max_points, 2);
  const double recent_first = recent_at(0).c[LightSample::t];
  // Raw samples when the recent window covers t0, or still holds the run from its start.
  if (t0 >= recent_first || recent_first <= run_first_) return query_recent(t0, t1, max_points);
  return query_overview(t0, t1, max_points);
}

HistoryColumns HistoryStore::query_recent(double t0, double t1, std::size_t max_points) const {
  HistoryColumns out;
  auto time_at = [&](std::size_t i) { return recent_at(i).c[LightSample::t]; };
  std::size_t lo = 0, hi = recent_size_;
  while (lo < hi) {  // first index with t >= t0
    const std::size_t mid = (lo + hi) / 2;
    if (time_at(mid) < t0) lo = mid + 1;
    else hi = mid;
  }
  std::size_t end = lo;
  while (end < recent_size_ && time_at(end) <= t1) ++end;
  const std::size_t n = end - lo;
  out.resolution = opt_.interval;
  if (n <= max_points) {
    for (int k = 0; k < K; ++k) out.c[k].reserve(n);
    for (std::size_t i = lo; i < end; ++i)
      for (int k = 0; k < K; ++k) out.c[k].push_back(recent_at(i).c[k]);
    return out;
  }
  out.envelope = true;
  const std::size_t buckets = max_points / 2;
  for (std::size_t b = 0; b < buckets; ++b) {
    const std::size_t first = lo + n * b / buckets, last = lo + n * (b + 1) / buckets;
    if (first < last) push_envelope(out, first, last, [&](std::size_t i) -> const auto& { return recent_at(i).c; });
  }
  out.resolution = (time_at(end - 1) - time_at(lo)) / buckets;
  return out;
}

HistoryColumns HistoryStore::query_overview(double t0, double t1, std::size_t max_points) const {
  HistoryColumns out;
  // The buckets overlapping [t0, t1], merged further if there are too many.
  std::size_t first = 0;
  while (first < overview_.size() && overview_[first].t_last < t0) ++first;
  std::size_t end = first;
  while (end < overview_.size() && overview_[end].t_first <= t1) ++end;
  const std::size_t n = end - first;
  out.envelope = true;
  out.resolution = bucket_width_;
  const std::size_t groups = std::min(n, max_points / 2);
  for (std::size_t g = 0; g < groups; ++g) {
    const std::size_t a = first + n * g / groups, b = first + n * (g + 1) / groups;
    std::array<double, K> lo = overview_[a].lo, hi = overview_[a].hi;
    for (std::size_t i = a + 1; i < b; ++i)
      for (int k = 0; k < K; ++k) {
        lo[k] = std::min(lo[k], overview_[i].lo[k]);
        hi[k] = std::max(hi[k], overview_[i].hi[k]);
      }
    lo[LightSample::t] = overview_[a].t_first;
    hi[LightSample::t] = overview_[b - 1].t_last;
    for (int k = 0; k < K; ++k) {
      out.c[k].push_back(lo[k]);
      out.c[k].push_back(hi[k]);
    }
  }
  if (groups) out.resolution = bucket_width_ * static_cast<double>(n) / groups;
  return out;
}

}  // namespace hstsim::runtime
