#pragma once
// The compact /ws encoding (subprotocol hstsim.binary.v1, server/INTERFACES.md "Compact
// encoding"): a sample batch or a piece of the history as one binary frame of typed columns.
//
//   bytes 0-3   "HSC1"
//   bytes 4-7   L, uint32 little-endian: the length of the header that follows
//   8 .. 8+L    the header, UTF-8 JSON: the message's fields as the JSON encoding has them (type,
//               seq, epoch, state, runs without their columns, ...), "points": N, "columns":
//               ["0.t:f64", "0.x:f64", "1.t:f64", ..., "0.v:f32", ...], "K.CH" being channel CH
//               of run K; padded with spaces so that 8 + L is a multiple of 8
//   then        the columns in the header's order, N values each, little-endian; the float64
//               columns first, so that every column starts aligned to its element size (a
//               browser's Float64Array and Float32Array read them in place)
//
// Time and the positions stay float64: time is every plot's axis and must be exact, and x, xm
// grow without bound along a run (float32's step is 8 mm at 100 km, coarser than the tracking
// error it would be compared with). Every other channel is float32 (7 significant digits, like the
// JSON encoding's 7; NaN stays NaN, small integers such as mode stay exact), far below a pixel.

#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/runtime/sim_runner.hpp"
#include "server/codec/api_codec.hpp"

namespace hstsim::codec {

inline constexpr const char* kBinarySubprotocol = "hstsim.binary.v1";
inline constexpr const char kColumnsMagic[4] = {'H', 'S', 'C', '1'};

/// Whether channel `k` (LightSample::Channel) goes as float64 in the compact encoding.
bool channel_is_f64(int k);

/// Rows [first, first + count) of one run's columns, written under the names "K.CH" (K: the
/// run's index in the session, CH: the channel).
struct FrameRun {
  std::size_t index = 0;
  const runtime::HistoryColumns* columns = nullptr;
  std::size_t first = 0;
};

/// One frame of `count` rows: `header`'s fields (in their order) plus points and columns, then
/// the runs' columns, every run's float64 ones first and then every run's float32 ones.
std::string columns_frame(nlohmann::ordered_json header, const std::vector<FrameRun>& runs, std::size_t count);

/// The binary twin of batch_to_json: the same fields with each run's object in "runs" without its
/// columns, which follow as "K.t", "K.x", ... for run K.
std::string batch_to_binary(const SamplesMessage& m);

/// The twin of history_message in frames of at most `points_per_part` rows of one run each, run
/// by run in time order, each with "part" (from 0) and "parts" over all runs and the whole
/// message's "epoch" and "runs" (each run's fields of history_fields.hpp, the columns left out);
/// a run has at least one part (an empty history is one part of 0 points).
std::vector<std::shared_ptr<const std::string>> history_parts(const runtime::SessionHistories& h, std::size_t points_per_part);

}  // namespace hstsim::codec
