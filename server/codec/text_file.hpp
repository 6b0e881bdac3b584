#pragma once
// Whole files read and written as they are (bytes, no newline translation): the scenario and
// line files, campaign and tune records, the web assets. A write is whole or not at all, so
// that an interrupted run never leaves half a record (campaign.json, summary.json, tune.json)
// that --resume would then read.

#include <string>

namespace hstsim::codec {

/// The whole of the file at `path`. Throws std::runtime_error "cannot read PATH: REASON" (the
/// system's reason); a caller to whom the file is the user's turns it into a Refusal naming its
/// field.
std::string read_text_file(const std::string& path);

/// Writes `text` to a temporary file beside `path` and renames it over `path`. Throws
/// std::runtime_error naming the file and the reason.
void write_text_file(const std::string& path, const std::string& text);

}  // namespace hstsim::codec
