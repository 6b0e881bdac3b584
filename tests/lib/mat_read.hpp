#pragma once
// Reading hstsim's MAT files back in tests, with matio's C API (the library a MATLAB-free user
// reads them with too), and comparing what they hold with the CSV the same data was written to.

#include <gtest/gtest.h>
#include <matio.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "server/codec/csv_fields.hpp"

namespace hstsim::testing_mat {

/// A char variable's text; "<not text>" for anything else. v5 keeps our UTF-8 bytes; v7.3
/// (HDF5) text reads back as 16-bit code units, as MATLAB stores it (our texts are ASCII).
inline std::string mat_text(const matvar_t* v) {
  if (!v || v->class_type != MAT_C_CHAR) return "<not text>";
  if (v->data_size == 0 || !v->data) return "";
  const std::size_t n = v->nbytes / v->data_size;
  if (v->data_size == 1) return std::string(static_cast<const char*>(v->data), n);
  std::string out;
  for (std::size_t i = 0; i < n; ++i) out += static_cast<char>(static_cast<const std::uint16_t*>(v->data)[i]);
  return out;
}

/// Whether `d` is bit for bit the double the CSV cell reads back as ("nan" is any NaN, as the
/// CSV writes every NaN; an empty cell is NaN too when `empty_is_nan`).
inline bool same_as_cell(double d, const std::string& cell, bool empty_is_nan = false) {
  if (cell == "nan" || (empty_is_nan && cell.empty())) return std::isnan(d);
  char* end = nullptr;
  const double back = std::strtod(cell.c_str(), &end);
  if (cell.empty() || *end != '\0') return false;
  return std::memcmp(&back, &d, sizeof back) == 0;
}

/// Whether the MAT file `mat` holds trace.csv `csv` (header and rows): one n x 1 double column
/// per CSV column, every value bit for bit its cell, t as the CSV prints it (12 significant
/// digits of the full double the file keeps). `compared` counts the values.
inline ::testing::AssertionResult mat_holds_trace_csv(mat_t* mat, const std::string& csv, std::size_t& compared) {
  std::stringstream lines(csv);
  std::string header;
  std::getline(lines, header);
  const std::vector<std::string> names = codec::split_csv_line(header);
  std::vector<std::vector<std::string>> cells;
  for (std::string line; std::getline(lines, line);) cells.push_back(codec::split_csv_line(line));
  compared = 0;
  for (std::size_t k = 0; k < names.size(); ++k) {
    matvar_t* v = Mat_VarRead(mat, names[k].c_str());
    if (!v) return ::testing::AssertionFailure() << "no variable " << names[k];
    struct Free {
      matvar_t* v;
      ~Free() { Mat_VarFree(v); }
    } free_v{v};
    if (v->class_type != MAT_C_DOUBLE || v->rank != 2 || v->dims[0] != cells.size() || v->dims[1] != 1)
      return ::testing::AssertionFailure() << names[k] << " is not a " << cells.size() << " x 1 double vector";
    const double* d = static_cast<const double*>(v->data);
    for (std::size_t i = 0; i < cells.size(); ++i) {
      if (cells[i].size() != names.size()) return ::testing::AssertionFailure() << "CSV row " << i << " is short";
      const std::string& cell = cells[i][k];
      bool same = false;
      if (k == 0) {
        char buf[32];
        const auto r = std::to_chars(buf, buf + sizeof buf, d[i], std::chars_format::general, 12);
        same = std::string(buf, r.ptr) == cell;
      } else {
        same = same_as_cell(d[i], cell);
      }
      if (!same) return ::testing::AssertionFailure() << names[k] << ", row " << i << ": the CSV has " << cell;
      ++compared;
    }
  }
  return ::testing::AssertionSuccess();
}

}  // namespace hstsim::testing_mat
