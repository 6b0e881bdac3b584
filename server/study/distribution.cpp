#include "server/study/distribution.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>

#include "server/codec/json_reader.hpp"

namespace hstsim::study {

using nlohmann::json;

namespace {

constexpr double kMaxExactInteger = 9007199254740992.0;  // 2^53: integers beyond it are not all doubles
constexpr std::uint64_t kMaxGridPoints = 1'000'000;

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t");
  return s.substr(b, e - b + 1);
}

/// The arguments between the parentheses, split at commas outside double quotes.
std::vector<std::string> split_arguments(const std::string& inner, const std::string& path, const std::string& text) {
  std::vector<std::string> args;
  std::string cur;
  bool quoted = false;
  for (char c : inner) {
    if (c == '"') quoted = !quoted;
    if (c == ',' && !quoted) {
      args.push_back(trim(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  if (quoted) throw Refusal(path, "\"" + text + "\": a quoted value is not closed");
  args.push_back(trim(cur));
  if (args.size() == 1 && args[0].empty()) args.clear();
  return args;
}

/// A JSON number from a token: an integer when written as one ("16", "-3"), else a double.
bool parse_number(const std::string& tok, json& out) {
  if (tok.empty()) return false;
  const char* b = tok.data();
  const char* e = tok.data() + tok.size();
  if (tok.find_first_of(".eE") == std::string::npos) {
    long long i = 0;
    const auto r = std::from_chars(b, e, i);
    if (r.ec == std::errc() && r.ptr == e && std::abs(static_cast<double>(i)) <= kMaxExactInteger) {
      out = static_cast<std::int64_t>(i);
      return true;
    }
  }
  double d = 0;
  const auto r = std::from_chars(b, e, d, std::chars_format::general);
  if (r.ec != std::errc() || r.ptr != e || !std::isfinite(d)) return false;
  out = d;
  return true;
}

bool is_word(const std::string& s) {
  if (s.empty() || !(std::isalpha(static_cast<unsigned char>(s[0])) || s[0] == '_')) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.';
  });
}

json choice_value(const std::string& tok, const std::string& path, const std::string& text) {
  json v;
  if (parse_number(tok, v)) return v;
  if (tok == "true") return true;
  if (tok == "false") return false;
  if (tok.size() >= 2 && tok.front() == '"' && tok.back() == '"') {
    const std::string s = tok.substr(1, tok.size() - 2);
    if (s.find('"') != std::string::npos) throw Refusal(path, "\"" + text + "\": a value holds a quote");
    return s;
  }
  if (is_word(tok)) return tok;
  throw Refusal(path, "\"" + text + "\": \"" + tok +
                          "\" is not a number, true, false, a word or a \"quoted string\"");
}

double number_argument(const std::string& tok, const char* name, const std::string& path, const std::string& text) {
  json v;
  if (!parse_number(tok, v))
    throw Refusal(path, "\"" + text + "\": " + name + " = \"" + tok + "\" is not a finite number");
  return v.get<double>();
}

double integer_argument(const std::string& tok, const char* name, const std::string& path, const std::string& text) {
  json v;
  if (!parse_number(tok, v) || !v.is_number_integer())
    throw Refusal(path, "\"" + text + "\": " + name + " = \"" + tok + "\" is not an integer (at most 2^53)");
  return v.get<double>();
}

bool is_integer_value(const json& v) { return v.is_number_integer() || v.is_number_unsigned(); }

json number_json(double v, bool integral) {
  if (integral) return static_cast<std::int64_t>(v);
  return v;
}

}  // namespace

bool Distribution::integral() const {
  switch (kind) {
    case DistKind::integer: return true;
    case DistKind::grid:
      for (std::uint64_t k = 0; k < points; ++k)
        if (!is_integer_value(grid_point(k))) return false;
      return true;
    case DistKind::choice: return std::all_of(choices.begin(), choices.end(), is_integer_value);
    default: return false;
  }
}

bool Distribution::numeric() const {
  if (kind != DistKind::choice) return true;
  return std::all_of(choices.begin(), choices.end(), [](const json& v) { return v.is_number(); });
}

bool Distribution::strings() const {
  return kind == DistKind::choice && std::all_of(choices.begin(), choices.end(), [](const json& v) { return v.is_string(); });
}

bool Distribution::booleans() const {
  return kind == DistKind::choice && std::all_of(choices.begin(), choices.end(), [](const json& v) { return v.is_boolean(); });
}

json Distribution::draw(DrawStream& s) const {
  switch (kind) {
    case DistKind::uniform: return a + (b - a) * s.next_unit();
    case DistKind::loguniform: {
      const double la = std::log(a), lb = std::log(b);
      return std::clamp(std::exp(la + (lb - la) * s.next_unit()), a, b);
    }
    case DistKind::normal: {
      const double u1 = s.next_open_unit();
      const double u2 = s.next_unit();
      return a + b * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
    }
    case DistKind::integer: {
      const auto lo = static_cast<std::int64_t>(a);
      const auto span = static_cast<std::uint64_t>(static_cast<std::int64_t>(b) - lo) + 1;
      return lo + static_cast<std::int64_t>(s.next_below(span));
    }
    case DistKind::choice: return choices[static_cast<std::size_t>(s.next_below(choices.size()))];
    case DistKind::grid: break;
  }
  return grid_point(0);
}

json Distribution::grid_point(std::uint64_t k) const {
  if (points <= 1) return number_json(a, std::floor(a) == a && std::abs(a) <= kMaxExactInteger);
  const double n1 = static_cast<double>(points - 1);
  const double kk = static_cast<double>(k);
  const double v = k + 1 == points ? b : (a * (n1 - kk) + b * kk) / n1;
  return number_json(v, std::floor(v) == v && std::abs(v) <= kMaxExactInteger && std::floor(a) == a && std::floor(b) == b);
}

Distribution parse_distribution(const std::string& raw, const std::string& path) {
  const std::string text = trim(raw);
  const auto open = text.find('(');
  if (open == std::string::npos || text.back() != ')')
    throw Refusal(path, "\"" + text +
                            "\" is not a distribution: uniform(a,b), loguniform(a,b), normal(mu,sigma), "
                            "int(a,b), choice(x,y,...) or grid(a,b,n)");
  const std::string name = trim(text.substr(0, open));
  const std::vector<std::string> args = split_arguments(text.substr(open + 1, text.size() - open - 2), path, text);
  Distribution d;
  d.text = text;
  auto want = [&](std::size_t n, const char* form) {
    if (args.size() != n)
      throw Refusal(path, "\"" + text + "\": " + name + " takes " + std::to_string(n) + " arguments: " + form);
  };
  auto fail = [&](const std::string& why) { throw Refusal(path, "\"" + text + "\": " + why); };
  if (name == "uniform" || name == "loguniform") {
    want(2, (name + "(a, b)").c_str());
    d.kind = name == "uniform" ? DistKind::uniform : DistKind::loguniform;
    d.a = number_argument(args[0], "a", path, text);
    d.b = number_argument(args[1], "b", path, text);
    if (!(d.a < d.b)) fail("a must be less than b");
    if (d.kind == DistKind::loguniform && !(d.a > 0)) fail("a loguniform range must be positive (0 < a < b)");
    if (!std::isfinite(d.b - d.a)) fail("the range b - a overflows");
  } else if (name == "normal") {
    want(2, "normal(mu, sigma)");
    d.kind = DistKind::normal;
    d.a = number_argument(args[0], "mu", path, text);
    d.b = number_argument(args[1], "sigma", path, text);
    if (!(d.b > 0)) fail("sigma must be positive");
  } else if (name == "int") {
    want(2, "int(a, b), both ends included");
    d.kind = DistKind::integer;
    d.a = integer_argument(args[0], "a", path, text);
    d.b = integer_argument(args[1], "b", path, text);
    if (!(d.a <= d.b)) fail("a must not exceed b");
  } else if (name == "choice") {
    d.kind = DistKind::choice;
    if (args.empty()) fail("choice needs at least one value");
    for (const std::string& a : args) d.choices.push_back(choice_value(a, path, text));
    const bool all_numbers = d.numeric();
    const bool all_strings = d.strings(), all_bools = d.booleans();
    if (!all_numbers && !all_strings && !all_bools) fail("the values mix numbers, words and booleans");
  } else if (name == "grid") {
    want(3, "grid(a, b, n): n points from a to b");
    d.kind = DistKind::grid;
    d.a = number_argument(args[0], "a", path, text);
    d.b = number_argument(args[1], "b", path, text);
    const double n = integer_argument(args[2], "n", path, text);
    if (n < 1 || n > static_cast<double>(kMaxGridPoints)) fail("n must be 1 .. " + std::to_string(kMaxGridPoints));
    d.points = static_cast<std::uint64_t>(n);
    if (d.points == 1 && d.a != d.b) fail("a grid of one point needs a == b");
    if (d.points > 1 && !(d.a < d.b)) fail("a must be less than b");
  } else {
    fail("unknown distribution \"" + name + "\" (uniform, loguniform, normal, int, choice, grid)");
  }
  return d;
}

}  // namespace hstsim::study
