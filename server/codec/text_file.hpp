#pragma once
// Whole files read and written as they are (bytes, no newline translation): the scenario and
// line files, campaign and tune records, the web assets. A write is whole or not at all, so
// that an interrupted run never leaves half a record (campaign.json, summary.json, tune.json)
// that --resume would then read.

#include <stdexcept>
#include <string>
#include <utility>

namespace hstsim::codec {

/// read_text_file's failure: what() is "cannot read PATH: REASON"; reason() is the system's reason
/// alone, for a caller whose message names the file already (as the user gave it).
class ReadError : public std::runtime_error {
 public:
  ReadError(const std::string& path, std::string reason)
      : std::runtime_error("cannot read " + path + ": " + reason), reason_(std::move(reason)) {}
  const std::string& reason() const { return reason_; }

 private:
  std::string reason_;
};

/// The whole of the file at `path`. Throws ReadError; a caller to whom the file is the user's
/// turns it into a Refusal naming its field.
std::string read_text_file(const std::string& path);

/// Writes `text` to a temporary file beside `path` and renames it over `path`. Throws
/// std::runtime_error naming the file and the reason.
void write_text_file(const std::string& path, const std::string& text);

}  // namespace hstsim::codec
