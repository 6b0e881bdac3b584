#pragma once
// The study's small JSON files (campaign.json, summary.json, tune.json, tuned.scenario.json):
// written whole or not at all, so that an interrupted run never leaves half a record that
// --resume would then read.

#include <string>

namespace hstsim::study {

/// Writes `text` to a temporary file beside `path` and renames it over `path`. Throws
/// std::runtime_error naming the file and the reason.
void write_text_file(const std::string& path, const std::string& text);

}  // namespace hstsim::study
