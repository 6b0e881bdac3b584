#pragma once
// The compact /ws encoding (subprotocol hstsim.binary.v1, server/INTERFACES.md "Compact
// encoding"): a sample batch or a piece of the history as one binary frame of typed columns.
//
//   bytes 0-3   "HSC1"
//   bytes 4-7   L, uint32 little-endian: the length of the header that follows
//   8 .. 8+L    the header, UTF-8 JSON: the message's fields as the JSON encoding has them (type,
//               seq, state, ...), "points": N, "columns": ["t:f64", "x:f64", "v:f32", ...];
//               padded with spaces so that 8 + L is a multiple of 8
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

namespace hstsim::codec {

inline constexpr const char* kBinarySubprotocol = "hstsim.binary.v1";
inline constexpr const char kColumnsMagic[4] = {'H', 'S', 'C', '1'};

/// Whether channel `k` (LightSample::Channel) goes as float64 in the compact encoding.
bool channel_is_f64(int k);

/// Float32 columns beyond a history's channels, by name (a compared run's "pid.e").
using ExtraColumns = std::vector<std::pair<std::string, std::vector<double>>>;

/// One frame: `header`'s fields (in their order) plus points and columns, then the columns of `h`'s rows
/// [first, first + count), then `extra`'s (float32, as many rows as h).
std::string columns_frame(nlohmann::ordered_json header, const runtime::HistoryColumns& h, std::size_t first, std::size_t count,
                          const ExtraColumns& extra = {});

/// The binary twin of batch_to_json: the same fields, the same samples; a comparison's other runs
/// as "runs": [names] in the header and the float32 columns "NAME.e", "NAME.ev", "NAME.F".
std::string batch_to_binary(const runtime::StreamBatch& b, const runtime::Snapshot& s, double wall_ms);

/// The history in binary frames of at most `points_per_part` rows each, in time order, each with
/// "part" (from 0) and "parts"; at least one frame (an empty history is one frame of 0 points).
/// A compared run's other than the primary's carries "run": NAME after "type".
std::vector<std::shared_ptr<const std::string>> history_parts(const runtime::HistoryColumns& h, std::size_t points_per_part,
                                                              const std::string& run = "");

}  // namespace hstsim::codec
