#pragma once
// GET /api/trace?from&to&run&runs&format&mat_version&max_points&every_steps as one typed value,
// read and refused in one place (server/INTERFACES.md, "GET /api/trace").

#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

#include "server/codec/mat_writer.hpp"
#include "server/codec/trace_format.hpp"
#include "server/http/http_types.hpp"

namespace hstsim::http {

using codec::TraceFormat;

struct TraceQuery {
  double from = -std::numeric_limits<double>::infinity();  // s
  double to = std::numeric_limits<double>::infinity();     // s, >= from
  TraceFormat format = TraceFormat::json;
  bool all_runs = false;                   // runs=all: every run of the load (JSON only)
  std::optional<std::string> run;          // the compared run named; nullopt: the primary
  codec::MatVersion mat_version = codec::MatVersion::v5;
  std::size_t max_points = 5000;           // kMin..kMaxTracePoints; without it 5000 for JSON, the maximum for a file
  std::uint64_t every_steps = 0;           // a file's row every N steps; 0: not asked

  /// A CSV or MAT file (an exact replay) rather than the JSON history.
  bool file() const { return format != TraceFormat::json; }
  std::optional<std::string_view> run_view() const {
    return run ? std::optional<std::string_view>(*run) : std::nullopt;
  }
};

/// The query of `req`; throws Refusal naming the first parameter that is wrong, checked in
/// the order: the numbers, to before from, format, runs, mat_version, max_points, every_steps.
TraceQuery trace_query_from(const HttpRequest& req);

}  // namespace hstsim::http
