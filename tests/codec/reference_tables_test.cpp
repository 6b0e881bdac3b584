// The reference tables of server/INTERFACES.md against the field lists the code reads, writes
// and validates with (engine/core/spec_fields.hpp, the gain table, engine/core/line_fields.hpp):
// the flat sections, the elements of the scenario's arrays, their members that are not numbers
// (effort curves, arrays of objects, signals: spec_fields.hpp's member lists), the controller
// and a line file's own fields, driving, sections and stations. A setting added, renamed or
// given another default or range in one place and not in the other fails here.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "engine/core/gain_rules.hpp"
#include "engine/core/line_fields.hpp"
#include "engine/core/spec_fields.hpp"
#include "server/codec/line_codec.hpp"
#include "server/codec/line_csv.hpp"

namespace hstsim {
namespace {

using Row = std::vector<std::string>;

std::string trim(const std::string& s) {
  const std::size_t a = s.find_first_not_of(' '), b = s.find_last_not_of(' ');
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

/// The cells of a table row "| a | b \| c |": split on the unescaped bars.
Row cells(const std::string& line) {
  Row out;
  std::string cell;
  for (std::size_t i = 1; i < line.size(); ++i) {
    if (line[i] == '|' && line[i - 1] != '\\') {
      out.push_back(trim(cell));
      cell.clear();
    } else {
      cell += line[i];
    }
  }
  return out;
}

/// The body rows of the n-th table (from 0) after the heading `heading`.
std::vector<Row> table_after(const std::string& heading, int n = 0) {
  std::ifstream in(HSTSIM_SOURCE_DIR "/server/INTERFACES.md");
  std::string line;
  bool under = false, in_table = false;
  int seen = -1;
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    if (line.rfind("#", 0) == 0) {
      if (under) break;
      under = line == heading;
      continue;
    }
    if (!under) continue;
    const bool row = line.rfind("|", 0) == 0;
    if (row && !in_table) {
      ++seen;
      in_table = true;
      std::getline(in, line);  // the separator
      continue;
    }
    in_table = row;
    if (row && seen == n) rows.push_back(cells(line));
  }
  return rows;
}

std::string code(const char* key) { return std::string("`") + key + "`"; }

/// The leading number of a default cell ("4e5", "0.85", "null (no limit)" = +inf).
double default_of(const std::string& cell) {
  if (cell.rfind("null", 0) == 0) return kInf;
  char* end = nullptr;
  const double v = std::strtod(cell.c_str(), &end);
  EXPECT_NE(end, cell.c_str()) << "no number in the default " << cell;
  return v;
}

/// The rows of `rows` that state `fields`, named `PREFIXKEY`, checked against them: type and
/// unit, default (the struct's; "required"; or null/absent for an optional one) and the rule the
/// cell starts with. Returns the keys it found.
template <class S>
std::vector<std::string> expect_rows_match(const std::vector<Row>& rows, std::span<const SpecField<S>> fields,
                                           const std::string& prefix = "") {
  static const S kDefaults{};
  std::vector<std::string> keys;
  for (const SpecField<S>& f : fields) {
    const std::string key = prefix + f.key;
    SCOPED_TRACE(key);
    const Row* row = nullptr;
    for (const Row& r : rows)
      if (r.at(0) == code(key.c_str())) row = &r;
    EXPECT_NE(row, nullptr) << "no row for the field";
    if (!row) continue;
    keys.push_back(row->at(0));
    if (row->size() < 4u) {
      ADD_FAILURE() << "a row of " << row->size() << " cells";
      continue;
    }
    std::string type = f.integer ? "integer" : "number";
    if (*f.unit) type += std::string(", ") + f.unit;
    if (f.null_allowed()) type += ", or null";
    EXPECT_EQ(row->at(1), type);
    const std::string& def = row->at(2);
    if (f.required) {
      EXPECT_EQ(def, "required");
    } else if (f.optional) {
      EXPECT_FALSE((kDefaults.*f.optional).has_value()) << "an optional field set by default";
      EXPECT_TRUE(def.rfind("null", 0) == 0 || def.rfind("absent", 0) == 0) << "default " << def;
    } else {
      EXPECT_EQ(default_of(def), f.value(kDefaults));
    }
    EXPECT_EQ(row->at(3).rfind(range_rule(f.range, f.after), 0), 0u) << "rules " << row->at(3);
  }
  return keys;
}

/// Whether a row states one number.
bool scalar_row(const Row& r) { return r.at(1).rfind("number", 0) == 0 || r.at(1).rfind("integer", 0) == 0; }

/// And no scalar in the table that the lists do not have.
void expect_no_other_scalars(const std::vector<Row>& rows, const std::vector<std::string>& keys) {
  for (const Row& r : rows) {
    if (!scalar_row(r)) continue;
    EXPECT_NE(std::find(keys.begin(), keys.end(), r.at(0)), keys.end())
        << r.at(0) << " is documented as a scalar setting but not in the field list";
  }
}

/// A row for each of a section's members that are not one of its fields (`members`), and no other
/// such row directly in the table (a member's own fields, "table[i].v", are rows of their lists).
/// `field_row`: whether a row is of a field (a scenario's: a number).
void expect_members_match(const std::vector<Row>& rows, std::span<const char* const> members,
                          bool (*field_row)(const Row&) = scalar_row) {
  for (const char* m : members) {
    const bool found = std::any_of(rows.begin(), rows.end(), [&](const Row& r) { return r.at(0) == code(m); });
    EXPECT_TRUE(found) << "no row for the member " << m;
  }
  for (const Row& r : rows) {
    if (field_row(r) || r.at(0).find_first_of(".[") != std::string::npos) continue;
    const bool listed = std::any_of(members.begin(), members.end(), [&](const char* m) { return r.at(0) == code(m); });
    EXPECT_TRUE(listed) << r.at(0) << " is documented as a member but not in the section's list";
  }
}

/// "{k1, k2, ...}": an object's keys as a type cell writes them.
template <class S>
std::string braced_keys(std::span<const SpecField<S>> fields) {
  std::string out = "{";
  for (const SpecField<S>& f : fields) out += std::string(out.size() > 1 ? ", " : "") + f.key;
  return out + "}";
}

/// The type cell of the row of `key`; "" (and a failure) when there is none.
std::string type_of(const std::vector<Row>& rows, const char* key) {
  for (const Row& r : rows)
    if (r.at(0) == code(key)) return r.at(1);
  ADD_FAILURE() << "no row for " << key;
  return "";
}

/// The n-th table under `heading` states exactly the scalars of `fields` and the `members`.
template <class S>
void expect_table_matches(const std::string& heading, std::span<const SpecField<S>> fields,
                          std::span<const char* const> members, int n = 0) {
  SCOPED_TRACE(heading);
  const std::vector<Row> rows = table_after(heading, n);
  ASSERT_FALSE(rows.empty());
  expect_no_other_scalars(rows, expect_rows_match(rows, fields));
  expect_members_match(rows, members);
}

TEST(ReferenceTables, TrainInitialAndLimitsAreTheFieldLists) {
  expect_table_matches("### `train`", train_fields(), kTrainMembers);
  expect_table_matches("### `initial`", initial_fields(), {});
  expect_table_matches("### `limits`", limits_fields(), {});
}

TEST(ReferenceTables, TheTopLevelAndTheReferencesStartAreTheFieldLists) {
  expect_table_matches("### Top level", grid_fields(), kTopLevelMembers);
  expect_table_matches("### `reference`", reference_fields(), kReferenceMembers);
  const std::string transitions = type_of(table_after("### `reference`"), member_key::transitions);
  EXPECT_EQ(transitions.rfind("array of `" + braced_keys(transition_fields()) + "`", 0), 0u) << transitions;
}

TEST(ReferenceTables, AnEffortCurveIsItsFieldLists) {
  const std::vector<Row> rows = table_after("### `train`", 1);
  ASSERT_FALSE(rows.empty());
  std::vector<std::string> keys = expect_rows_match(rows, effort_curve_fields());
  for (const std::string& k : expect_rows_match(rows, effort_point_fields(), std::string(member_key::table) + "[i]."))
    keys.push_back(k);
  expect_no_other_scalars(rows, keys);
  expect_members_match(rows, kEffortCurveMembers);
  const std::string table = type_of(rows, member_key::table);
  EXPECT_EQ(table.rfind("array of `" + braced_keys(effort_point_fields()) + "`", 0), 0u) << table;
}

TEST(ReferenceTables, ASignalsTermsAreTheirShapes) {
  const std::vector<Row> rows = table_after("### Signals", 1);
  ASSERT_FALSE(rows.empty());
  std::vector<std::string> keys;
  for (const SignalTermShape& shape : signal_term_shapes()) {
    SCOPED_TRACE(shape.key);
    if (shape.bare) {
      ASSERT_EQ(shape.fields.size(), 1u);
      EXPECT_STREQ(shape.fields[0].key, shape.key) << "a bare term's one field is keyed by its kind";
    }
    for (const std::string& k : expect_rows_match(rows, shape.fields, shape.bare ? "" : std::string(shape.key) + "."))
      keys.push_back(k);
  }
  expect_no_other_scalars(rows, keys);
  expect_members_match(rows, {});
}

TEST(ReferenceTables, TheArraysElementsAreTheFieldLists) {
  expect_table_matches("### `reference`", transition_fields(), {}, 1);
  expect_table_matches("### `disturbance`", disturbance_fields(), kDisturbanceMembers);
  expect_table_matches("### `faults`", fault_fields(), kFaultMembers);
  {
    SCOPED_TRACE("modes");
    const std::vector<Row> rows = table_after("### `modes`");
    ASSERT_FALSE(rows.empty());
    std::vector<std::string> keys = expect_rows_match(rows, mode_start_fields());
    for (const std::string& k : expect_rows_match(rows, mode_fields())) keys.push_back(k);
    expect_no_other_scalars(rows, keys);
    expect_members_match(rows, kModeMembers);
    // The ramp's keys, as the row names them: "object `{a, b, c, theta, D}` of ...".
    std::string ramp = "object `{";
    for (int k = 0; k < kRampedParams; ++k) ramp += std::string(k ? ", " : "") + kRampKeys[k];
    ramp += "}`";
    bool found = false;
    for (const Row& r : rows)
      if (r.at(0) == code(member_key::ramp)) {
        found = true;
        EXPECT_EQ(r.at(1).rfind(ramp, 0), 0u) << r.at(1);
      }
    EXPECT_TRUE(found) << "no row for ramp";
  }
}

TEST(ReferenceTables, TheUncertaintyIsItsSignals) {
  const std::vector<Row> rows = table_after("### `uncertainty`");
  ASSERT_FALSE(rows.empty());
  expect_no_other_scalars(rows, {});
  expect_members_match(rows, kUncertaintyMembers);
}

TEST(ReferenceTables, TheControllersMembersAreItsList) {
  // Its numbers (`r1`, `r2`, `sigma`, `period`) are the gain table's, checked below.
  const std::vector<Row> rows = table_after("### `controller`");
  ASSERT_FALSE(rows.empty());
  expect_members_match(rows, kControllerMembers);
  const std::string projection = type_of(rows, member_key::projection);
  EXPECT_EQ(projection.rfind("`" + braced_keys(projection_fields()) + "`", 0), 0u) << projection;
}

TEST(ReferenceTables, TheControllersNumericSettingsAreTheGainTable) {
  const std::vector<Row> rows = table_after("### `controller`", 1);
  const std::vector<GainInfo>& table = gain_table();
  ASSERT_EQ(rows.size(), table.size());
  const ControllerSpec defaults;
  for (std::size_t i = 0; i < table.size(); ++i) {
    const GainInfo& g = table[i];
    const Row& r = rows[i];
    SCOPED_TRACE(g.name);
    ASSERT_EQ(r.size(), 5u);
    EXPECT_EQ(r[0], code(g.path));
    EXPECT_EQ(r[1], code(g.name));
    EXPECT_EQ(r[2], g.unit);
    switch (g.unset) {
      case GainUnset::never: EXPECT_EQ(default_of(r[3]), gain_value(defaults, g.name).value()); break;
      case GainUnset::scales_with_train: EXPECT_EQ(r[3].rfind("null: ", 0), 0u) << r[3]; break;
      case GainUnset::derived: EXPECT_EQ(r[3].rfind("derived: ", 0), 0u) << r[3]; break;
    }
    if (g.unset != GainUnset::never) {
      EXPECT_FALSE(gain_value(defaults, g.name)) << "a default that is not unset";
    }
    EXPECT_EQ(r[4], g.strictly_positive ? "> 0" : ">= 0");
  }
}

/// The rows of `rows` named `PREFIXKEY` ("sections[i].", "driving.", "" for the line's own) state
/// exactly `fields`: type and file unit, default (the struct's, in the file's unit; "required";
/// null for a member of two forms) and the rule the cell starts with.
template <class S>
void expect_line_rows_match(const std::vector<Row>& rows, const std::string& prefix, std::span<const LineFileField<S>> fields) {
  static const S kDefaults{};
  std::vector<std::string> keys;
  for (const LineFileField<S>& f : fields) {
    SCOPED_TRACE(prefix + f.key);
    const std::string key = "`" + prefix + f.key + "`";
    keys.push_back(key);
    const Row* row = nullptr;
    for (const Row& r : rows)
      if (r.at(0) == key) row = &r;
    ASSERT_NE(row, nullptr) << "no row for the field";
    ASSERT_EQ(row->size(), 4u);
    std::string type = f.text ? "string" : f.flag ? "boolean" : "number";
    if (*f.unit) type += std::string(", ") + f.unit;
    if (f.other) type += ", or null";
    EXPECT_EQ(row->at(1), type);
    const std::string& def = row->at(2);
    if (f.required) {
      EXPECT_EQ(def, "required");
    } else if (f.text) {
      EXPECT_EQ(def, "`\"" + kDefaults.*f.text + "\"`");
    } else if (f.flag) {
      EXPECT_EQ(def, kDefaults.*f.flag ? "true" : "false");
    } else if (f.other) {
      EXPECT_EQ(def.rfind("null", 0), 0u) << "default " << def;
    } else {
      EXPECT_EQ(default_of(def), codec::line_units::file_value(f, kDefaults.*f.number));
    }
    const char* start = nullptr;
    for (const LineFileField<S>& g : fields) {
      if (f.start && g.number == f.start && !start) start = g.key;
    }
    EXPECT_EQ(row->at(3).rfind(line_range_rule(f.range, start), 0), 0u) << "rules " << row->at(3);
  }
  // And no other scalar directly under the prefix (the arrays are rows of their own).
  for (const Row& r : rows) {
    const std::string& k = r.at(0);
    if (k.rfind("`" + prefix, 0) != 0 || k.find_first_of(".[", prefix.size() + 1) != std::string::npos) continue;
    const std::string& type = r.at(1);
    if (type.rfind("number", 0) != 0 && type.rfind("string", 0) != 0 && type.rfind("boolean", 0) != 0) continue;
    EXPECT_NE(std::find(keys.begin(), keys.end(), k), keys.end()) << k << " is documented but not in the field list";
  }
}

/// The backquoted list after `after` in `text`, its line breaks as spaces.
std::string quoted_after(const std::string& text, const std::string& after) {
  const std::size_t at = text.find(after);
  if (at == std::string::npos) return "";
  const std::size_t a = text.find('`', at + after.size()), b = text.find('`', a + 1);
  std::string list = text.substr(a + 1, b - a - 1);
  std::replace(list.begin(), list.end(), '\n', ' ');
  return list;
}

TEST(ReferenceTables, TheLinesTableIsTheFieldLists) {
  const std::vector<Row> rows = table_after("### Lines");
  ASSERT_FALSE(rows.empty());
  expect_line_rows_match(rows, "", line_own_fields());
  expect_line_rows_match(rows, "sections[i].", line_section_fields());
  expect_line_rows_match(rows, "stations[i].", line_station_fields());
  expect_line_rows_match(rows, driving_path(""), line_driving_fields());
  expect_members_match(rows, kLineMembers, [](const Row& r) {
    for (const char* type : {"number", "string", "boolean"})
      if (r.at(1).rfind(type, 0) == 0) return true;
    return false;
  });
  for (const char* array : kLineMembers) EXPECT_EQ(type_of(rows, array).rfind("array", 0), 0u) << array;
  // And the CSV form's columns, as the paragraph after the table lists them.
  std::ifstream in(HSTSIM_SOURCE_DIR "/server/INTERFACES.md");
  std::stringstream doc;
  doc << in.rdbuf();
  const std::string text = doc.str().substr(doc.str().find("### Lines"));
  EXPECT_EQ(quoted_after(text, "the columns of the\nsame names ("), codec::join_names(codec::line_csv_columns()));
  EXPECT_EQ(quoted_after(text, "in any order; "), codec::join_names(codec::line_csv_required_columns()));
}

}  // namespace
}  // namespace hstsim
