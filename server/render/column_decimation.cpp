#include "server/render/column_decimation.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace hstsim::render {

namespace {

// NaN - NaN and inf - inf are NaN, x - x is 0 for every finite x: one subtraction, no branch.
inline bool finite(double y) { return y - y == 0.0; }

struct MinMax {
  double lo, hi;    // over the non-NaN values
  bool all_finite;  // no NaN, no infinity
};

// The hot loop of both passes over the data: two lanes at a time with SSE2 (every x86-64 has
// it), whose min/max return the second operand for a NaN, so NaNs drop out for free. GCC's
// generic vectors and auto-vectoriser both produced 2-4x slower code for this loop.
MinMax min_max(const double* v, std::size_t n) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  bool bad = false;
  std::size_t k = 0;
#if defined(__SSE2__)
  __m128d lo0 = _mm_set1_pd(lo), hi0 = _mm_set1_pd(hi), lo1 = lo0, hi1 = hi0;
  __m128d nonfinite = _mm_setzero_pd();
  const __m128d zero = _mm_setzero_pd();
  for (; k + 4 <= n; k += 4) {
    const __m128d a = _mm_loadu_pd(v + k), b = _mm_loadu_pd(v + k + 2);
    lo0 = _mm_min_pd(a, lo0);
    hi0 = _mm_max_pd(a, hi0);
    lo1 = _mm_min_pd(b, lo1);
    hi1 = _mm_max_pd(b, hi1);
    nonfinite = _mm_or_pd(nonfinite, _mm_or_pd(_mm_cmpneq_pd(_mm_sub_pd(a, a), zero), _mm_cmpneq_pd(_mm_sub_pd(b, b), zero)));
  }
  double l[2], h[2];
  _mm_storeu_pd(l, _mm_min_pd(lo0, lo1));
  _mm_storeu_pd(h, _mm_max_pd(hi0, hi1));
  lo = std::min(l[0], l[1]);
  hi = std::max(h[0], h[1]);
  bad = _mm_movemask_pd(nonfinite) != 0;
#endif
  for (; k < n; ++k) {
    const double y = v[k];
    lo = y < lo ? y : lo;
    hi = y > hi ? y : hi;
    bad |= !finite(y);
  }
  return {lo, hi, !bad};
}

/// An index in [i, j) holding y (there is one).
std::size_t find_value(const double* v, std::size_t i, std::size_t j, double y) {
  for (std::size_t k = i; k < j; ++k)
    if (v[k] == y) return k;
  return i;
}

class M4Writer {
 public:
  M4Writer(std::span<const double> v, std::vector<std::size_t>& out) : v_(v), out_(out) {}

  /// The column [i, j) (j > i). Min and max come from blocks of kBlock samples, so that finding
  /// where they are rescans one block instead of the column.
  void column(std::size_t i, std::size_t j) {
    constexpr std::size_t kBlock = 64;
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    std::size_t block_lo = i, block_hi = i;
    bool all_finite = true;
    for (std::size_t b = i; b < j; b += kBlock) {
      const MinMax m = min_max(v_.data() + b, std::min(kBlock, j - b));
      all_finite &= m.all_finite;
      if (m.lo < lo) lo = m.lo, block_lo = b;
      if (m.hi > hi) hi = m.hi, block_hi = b;
    }
    if (all_finite) {
      const std::size_t imn = find_value(v_.data(), block_lo, std::min(j, block_lo + kBlock), lo);
      const std::size_t imx = find_value(v_.data(), block_hi, std::min(j, block_hi + kBlock), hi);
      emit_run(i, imn, imx, j - 1);
      return;
    }
    // Rare: split the column into its finite runs.
    std::size_t run = i;
    for (std::size_t k = i; k < j; ++k) {
      if (finite(v_[k])) continue;
      if (k > run) finite_run(run, k);
      brk();
      run = k + 1;
    }
    if (j > run) finite_run(run, j);
  }

  void single(std::size_t i) {
    if (finite(v_[i])) push(i);
    else brk();
  }

 private:
  void finite_run(std::size_t a, std::size_t b) {
    std::size_t imn = a, imx = a;
    for (std::size_t k = a + 1; k < b; ++k) {
      if (v_[k] < v_[imn]) imn = k;
      if (v_[k] > v_[imx]) imx = k;
    }
    emit_run(a, imn, imx, b - 1);
  }
  void emit_run(std::size_t first, std::size_t imn, std::size_t imx, std::size_t last) {
    if (imn > imx) std::swap(imn, imx);
    push(first);
    push(imn);
    push(imx);
    push(last);
  }
  void push(std::size_t i) {
    if (out_.empty() || out_.back() == kBreak || out_.back() < i) out_.push_back(i);
  }
  void brk() {
    if (!out_.empty() && out_.back() != kBreak) out_.push_back(kBreak);
  }

  std::span<const double> v_;
  std::vector<std::size_t>& out_;
};

}  // namespace

void decimate_min_max(std::span<const double> t, std::span<const double> v, double t0, double t1, int columns,
                      std::vector<std::size_t>& out) {
  out.clear();
  const std::size_t n = std::min(t.size(), v.size());
  if (n == 0 || columns <= 0 || !(t1 > t0)) return;
  const auto tb = t.begin();
  const std::size_t begin = static_cast<std::size_t>(std::lower_bound(tb, tb + n, t0) - tb);
  const std::size_t end = static_cast<std::size_t>(std::upper_bound(tb + begin, tb + n, t1) - tb);

  M4Writer w(v, out);
  if (begin > 0) w.single(begin - 1);
  const double width = (t1 - t0) / columns;
  std::size_t i = begin;
  for (int c = 0; c < columns && i < end; ++c) {
    std::size_t j = end;
    if (c + 1 < columns) {
      const double edge = t0 + (c + 1) * width;
      j = static_cast<std::size_t>(std::lower_bound(tb + i, tb + end, edge) - tb);
    }
    if (j > i) w.column(i, j);
    i = j;
  }
  if (end < n) w.single(end);
  while (!out.empty() && out.back() == kBreak) out.pop_back();
}

ValueRange finite_range(std::span<const double> t, std::span<const double> v, double t0, double t1) {
  ValueRange r;
  const std::size_t n = std::min(t.size(), v.size());
  const auto tb = t.begin();
  const std::size_t begin = static_cast<std::size_t>(std::lower_bound(tb, tb + n, t0) - tb);
  const std::size_t end = static_cast<std::size_t>(std::upper_bound(tb + begin, tb + n, t1) - tb);
  if (end <= begin) return r;
  const MinMax m = min_max(v.data() + begin, end - begin);
  if (m.all_finite) {
    r.lo = m.lo;
    r.hi = m.hi;
    return r;
  }
  for (std::size_t k = begin; k < end; ++k) {
    const double y = v[k];
    if (!finite(y)) continue;
    r.lo = std::min(r.lo, y);
    r.hi = std::max(r.hi, y);
  }
  return r;
}

}  // namespace hstsim::render
