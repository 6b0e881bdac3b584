#pragma once
// The forms a run's trace is handed out in, and the bounds of a trace request, each spelled
// once: GET /api/trace reads them, `hstsim run --format` and a campaign's `formats` offer the
// file forms, the OpenAPI document and GET /api/meta list them (api_vocabulary.hpp).

#include "engine/core/enum_table.hpp"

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

}  // namespace hstsim::codec
