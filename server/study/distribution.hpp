#pragma once
// The distributions a campaign draws a scenario field from, as written on the command line or in
// a campaign file: uniform(a,b), loguniform(a,b), normal(mu,sigma), int(a,b), choice(x,y,...),
// grid(a,b,n). The transforms from random words to values are ours (std:: distributions differ
// between standard libraries), on the words of a DrawStream:
//   uniform     a + (b - a) u,                 u = next_unit() in [0, 1)
//   loguniform  exp(ln a + (ln b - ln a) u),   clamped to [a, b] against rounding
//   normal      mu + sigma sqrt(-2 ln u1) cos(2 pi u2)   (Box-Muller; u1 = next_open_unit(), u2 = next_unit())
//   int         a + next_below(b - a + 1)
//   choice      the value at next_below(count)
//   grid        not drawn: point k of n is (a (n-1-k) + b k) / (n-1), exact at both ends
// uniform, int, choice and grid use IEEE arithmetic only and give the same values everywhere;
// loguniform and normal also use the C library's exp, log, sqrt and cos.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "server/study/counter_rng.hpp"

namespace hstsim::study {

enum class DistKind { uniform, loguniform, normal, integer, choice, grid };

struct Distribution {
  DistKind kind = DistKind::uniform;
  double a = 0.0, b = 0.0;      // uniform, loguniform, int, grid: the bounds; normal: mu, sigma
  std::uint64_t points = 0;     // grid: n
  std::vector<nlohmann::json> choices;  // choice: numbers, strings or booleans
  std::string text;             // as written, e.g. "uniform(100, 900)"

  bool is_grid() const { return kind == DistKind::grid; }
  /// Every value it gives is an integer (int, a grid on integers, a choice of integers).
  bool integral() const;
  /// Every value it gives is a number (not a choice of strings or booleans).
  bool numeric() const;
  /// Every value is a string / a boolean.
  bool strings() const;
  bool booleans() const;

  /// A random draw (not for grids). Integers come back as JSON integers.
  nlohmann::json draw(DrawStream& stream) const;
  /// Grid point k in [0, points).
  nlohmann::json grid_point(std::uint64_t k) const;
};

/// Parses a distribution and checks its range; throws Refusal at `path` naming what is
/// wrong ("uniform(5, 1): a must be less than b").
Distribution parse_distribution(const std::string& text, const std::string& path);

}  // namespace hstsim::study
