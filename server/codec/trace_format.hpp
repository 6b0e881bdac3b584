#pragma once
// The forms a run's trace is handed out in, and the bounds of a trace request, each spelled
// once: GET /api/trace reads them, `hstsim run --format` and a campaign's `formats` offer the
// file forms, the OpenAPI document and GET /api/meta list them (api_vocabulary.hpp).

#include <cmath>
#include <cstdint>
#include <string>

#include "engine/core/enum_table.hpp"
#include "engine/core/error.hpp"

namespace hstsim::codec {

/// json: the history, for plots; csv and mat: a file, the run replayed exactly.
enum class TraceFormat { json, csv, mat };
inline constexpr EnumNames<TraceFormat, 3> kTraceFormats{
    "trace format", {"json", "csv", "mat"}, {TraceFormat::json, TraceFormat::csv, TraceFormat::mat}};
/// The file forms alone: trace.csv, trace.mat.
inline constexpr EnumNames<TraceFormat, 2> kTraceFileFormats{"trace file format", {"csv", "mat"}, {TraceFormat::csv, TraceFormat::mat}};

/// GET /api/trace's max_points (points of the JSON history, rows of a file) and every_steps.
inline constexpr long long kMinTracePoints = 2, kMaxTracePoints = 1'000'000;
inline constexpr long long kMinEverySteps = 1, kMaxEverySteps = 1'000'000'000;

/// `v` as a whole number within min..max, or a Refusal at `field` saying so.
inline long long integer_within(double v, long long min, long long max, const std::string& field) {
  if (!(v >= static_cast<double>(min) && v <= static_cast<double>(max)) || std::floor(v) != v)
    throw Refusal(field, "must be an integer within " + std::to_string(min) + ".." + std::to_string(max));
  return static_cast<long long>(v);
}

/// A file's row every `v` steps, as GET /api/trace's every_steps and `hstsim run --every-steps`
/// both take it: one rule and one wording for the two.
inline std::uint64_t every_steps_of(double v, const std::string& field) {
  return static_cast<std::uint64_t>(integer_within(v, kMinEverySteps, kMaxEverySteps, field));
}

}  // namespace hstsim::codec
