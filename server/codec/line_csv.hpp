#pragma once
// The CSV form of a line file (assets/lines/README.md): one table whose `kind` column says what a
// row is (a `section` of track or a `station`), preceded by `# key: value` settings (name,
// description, tunnel_drag_factor, driving.*). Read with the fast-cpp-csv-parser (Debian
// libfccp-dev: header by name, RFC 4180 quotes, CRLF, comments); the cells are converted and
// checked here so that every mistake names the file, the line as an editor numbers it, and the
// column.

#include <string>
#include <vector>

#include "engine/core/line.hpp"

namespace hstsim::codec {

/// The columns: `kind`, then the keys of a section's fields and of a station's
/// (line_fields.hpp), a key they share once. And those a header row must have: `kind` and the
/// required numbers (a text left out reads empty).
std::vector<std::string> line_csv_columns();
std::vector<std::string> line_csv_required_columns();

/// The line in `text`; throws Refusal with every mistake ("lines/x.csv:14: speed_limit_kmh:
/// must be > 0"), `file_name` being how the messages name the file.
LineSpec line_from_csv_text(const std::string& text, const std::string& file_name);

/// The CSV form, readable back by line_from_csv_text to the same LineSpec bit for bit.
std::string line_to_csv(const LineSpec& line);

}  // namespace hstsim::codec
