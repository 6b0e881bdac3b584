#pragma once
// The description of a run's history, the fields every encoding of a history writes with (or
// instead of) its columns: the JSON answers and messages (api_codec.cpp) and the compact frame's
// header (columns_frame.cpp). Listed once here; each encoding formats the values its own way.

#include <string>

#include "engine/runtime/session_recorder.hpp"

namespace hstsim::codec {

/// visit(key, value) for "envelope" (bool), "resolution" (double, s), "points" (std::size_t), in
/// the order the encodings write them.
template <class Visit>
void visit_history_fields(const runtime::HistoryColumns& h, Visit&& visit) {
  visit("envelope", h.envelope);
  visit("resolution", h.resolution);
  visit("points", h.size());
}

/// visit(key, value) for "name" (std::string) and then the history's fields: one run of a
/// session's history.
template <class Visit>
void visit_run_history_fields(const runtime::RunHistory& run, Visit&& visit) {
  visit("name", run.name);
  visit_history_fields(run.columns, visit);
}

}  // namespace hstsim::codec
