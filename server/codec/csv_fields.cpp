#include "server/codec/csv_fields.hpp"

#include <stdexcept>

namespace hstsim::codec {

std::string csv_field(const std::string& text) {
  std::string s = text;
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  const bool quote = s.find_first_of(",\"") != std::string::npos ||
                     (!s.empty() && (s.front() == ' ' || s.back() == ' '));
  if (!quote) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  std::size_t i = 0;
  bool field_quoted = false;
  while (i <= line.size()) {
    if (i == line.size()) {
      out.push_back(cur);
      break;
    }
    const char c = line[i];
    if (c == '"' && cur.empty() && !field_quoted) {
      field_quoted = true;
      ++i;
      for (;;) {
        if (i >= line.size()) throw std::runtime_error("a quoted field is not closed");
        if (line[i] == '"') {
          if (i + 1 < line.size() && line[i + 1] == '"') {
            cur += '"';
            i += 2;
            continue;
          }
          ++i;
          break;
        }
        cur += line[i++];
      }
      continue;
    }
    if (c == ',') {
      out.push_back(cur);
      cur.clear();
      field_quoted = false;
    } else {
      cur += c;
    }
    ++i;
  }
  return out;
}

}  // namespace hstsim::codec
