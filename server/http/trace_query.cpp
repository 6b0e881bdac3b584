#include "server/http/trace_query.hpp"

#include "server/codec/json_reader.hpp"
#include "server/http/api_context.hpp"

namespace hstsim::http {

namespace {

/// `?runs=all`: every run of the session in one answer, for a page that shows them together (one
/// read, so a scenario loaded meanwhile cannot leave it asking for a run that has gone).
bool wants_all_runs(const HttpRequest& req, TraceFormat format) {
  const auto it = req.query.find("runs");
  if (it == req.query.end()) return false;
  if (it->second != "all") throw Refusal("runs", "must be all (or leave it out and name one run with run)");
  if (req.query.count("run")) throw Refusal("runs", "is every run: leave out run, or leave out runs");
  if (format != TraceFormat::json)
    throw Refusal("runs", "applies to format=json only; a CSV or MAT file is one run, named with run");
  return true;
}

TraceFormat format_of(const HttpRequest& req) {
  const auto it = req.query.find("format");
  if (it == req.query.end()) return TraceFormat::json;
  if (const std::optional<TraceFormat> f = codec::kTraceFormats.value_of(it->second)) return *f;
  throw Refusal("format", "must be " + codec::kTraceFormats.alternatives());
}

}  // namespace

TraceQuery trace_query_from(const HttpRequest& req) {
  TraceQuery q;
  if (const auto from = query_number(req, "from")) q.from = *from;
  if (const auto to = query_number(req, "to")) q.to = *to;
  if (q.to < q.from) throw Refusal("to", "must not be before from");
  const std::optional<double> max_points = query_number(req, "max_points");
  const std::optional<double> every = query_number(req, "every_steps");
  q.format = format_of(req);
  q.all_runs = wants_all_runs(req, q.format);
  if (const auto it = req.query.find("run"); it != req.query.end()) q.run = it->second;
  if (const auto it = req.query.find("mat_version"); it != req.query.end()) {
    if (q.format != TraceFormat::mat) throw Refusal("mat_version", "applies to format=mat only");
    q.mat_version = codec::parse_mat_version(it->second, "mat_version");
    if (q.mat_version == codec::MatVersion::v73 && !codec::mat_v73_available())
      throw Refusal("mat_version", "this server's matio has no HDF5, so no MAT v7.3; use 5");
  }
  using codec::kMaxTracePoints, codec::kMinTracePoints;
  const double mp = max_points.value_or(q.file() ? static_cast<double>(kMaxTracePoints) : 5000);
  q.max_points = static_cast<std::size_t>(codec::integer_within(mp, kMinTracePoints, kMaxTracePoints, "max_points"));
  if (every && !q.file())
    throw Refusal("every_steps", "applies to format=csv and mat only (JSON is the history, for plots)");
  if (every) q.every_steps = codec::every_steps_of(*every, "every_steps");
  return q;
}

}  // namespace hstsim::http
