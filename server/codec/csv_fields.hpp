#pragma once
// CSV fields as hstsim's tables write them (trace.csv, a campaign's results.csv) and read them
// back: RFC 4180 quoting where a field needs it, one line per row.

#include <string>
#include <vector>

namespace hstsim::codec {

/// A field as CSV writes it: quoted (quotes doubled) when it holds a comma, a quote or blanks at
/// either end; line breaks become spaces.
std::string csv_field(const std::string& text);
/// The fields of one line, unquoted. Throws std::runtime_error for an unclosed quote.
std::vector<std::string> split_csv_line(const std::string& line);

}  // namespace hstsim::codec
