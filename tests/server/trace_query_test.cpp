// GET /api/trace's query, read by trace_query_from alone: its defaults, each refusal naming its
// parameter, and the server answering a bad query with exactly the parser's refusal.

#include <string>
#include <vector>

#include "server/codec/api_codec.hpp"
#include "server/codec/mat_writer.hpp"
#include "server/http/trace_query.hpp"
#include "server_fixture.hpp"

namespace hstsim::testing_client {
namespace {

using nlohmann::json;

http::HttpRequest get(const std::string& target) {
  http::HttpRequest req;
  req.method = "GET";
  req.target = target;
  EXPECT_TRUE(http::parse_target(target, req.path, req.query)) << target;
  return req;
}

/// The refusal of `target`'s query as "field: message" (empty: accepted).
std::string refusal(const std::string& target) {
  try {
    (void)http::trace_query_from(get(target));
  } catch (const Refusal& e) {
    return to_string(e.error());
  }
  return "";
}

TEST(TraceQuery, TheDefaultsAreTheWholeHistoryOfThePrimaryRun) {
  const http::TraceQuery q = http::trace_query_from(get("/api/trace"));
  EXPECT_EQ(q.format, http::TraceFormat::json);
  EXPECT_FALSE(q.file());
  EXPECT_EQ(q.from, -std::numeric_limits<double>::infinity());
  EXPECT_EQ(q.to, std::numeric_limits<double>::infinity());
  EXPECT_FALSE(q.run);
  EXPECT_FALSE(q.all_runs);
  EXPECT_EQ(q.max_points, 5000u);
  EXPECT_EQ(q.every_steps, 0u);
  EXPECT_EQ(q.mat_version, codec::MatVersion::v5);
}

TEST(TraceQuery, AFileIsEveryRowOfItsRunUnlessLimited) {
  const http::TraceQuery q = http::trace_query_from(get("/api/trace?format=csv&run=pid&from=1&to=2.5&every_steps=10"));
  EXPECT_EQ(q.format, http::TraceFormat::csv);
  EXPECT_TRUE(q.file());
  EXPECT_EQ(q.run, "pid");
  EXPECT_EQ(q.from, 1.0);
  EXPECT_EQ(q.to, 2.5);
  EXPECT_EQ(q.max_points, 1000000u);
  EXPECT_EQ(q.every_steps, 10u);
  EXPECT_TRUE(http::trace_query_from(get("/api/trace?runs=all")).all_runs);
  EXPECT_EQ(http::trace_query_from(get("/api/trace?format=mat&max_points=20")).max_points, 20u);
}

// One line per refusal, in the order the parameters are checked.
const std::vector<std::pair<std::string, std::string>> kRefused = {
    {"/api/trace?from=abc", "from: must be a number"},
    {"/api/trace?to=inf", "to: must be a number"},
    {"/api/trace?from=10&to=5", "to: must not be before from"},
    {"/api/trace?max_points=many", "max_points: must be a number"},
    {"/api/trace?every_steps=x", "every_steps: must be a number"},
    {"/api/trace?format=xml", "format: must be json, csv or mat"},
    {"/api/trace?format=", "format: must be json, csv or mat"},
    {"/api/trace?runs=some", "runs: must be all (or leave it out and name one run with run)"},
    {"/api/trace?runs=all&run=pid", "runs: is every run: leave out run, or leave out runs"},
    {"/api/trace?runs=all&format=csv", "runs: applies to format=json only; a CSV or MAT file is one run, named with run"},
    {"/api/trace?mat_version=5", "mat_version: applies to format=mat only"},
    {"/api/trace?format=mat&mat_version=6", "mat_version: must be 5 or 7.3"},
    {"/api/trace?max_points=1", "max_points: must be an integer within 2..1000000"},
    {"/api/trace?max_points=2.5", "max_points: must be an integer within 2..1000000"},
    {"/api/trace?format=csv&max_points=1000001", "max_points: must be an integer within 2..1000000"},
    {"/api/trace?every_steps=10", "every_steps: applies to format=csv and mat only (JSON is the history, for plots)"},
    {"/api/trace?format=csv&every_steps=0", "every_steps: must be an integer within 1..1000000000"},
    {"/api/trace?format=mat&every_steps=1.5", "every_steps: must be an integer within 1..1000000000"},
    // The first wrong parameter is the one named.
    {"/api/trace?format=xml&max_points=1&from=x", "from: must be a number"},
    {"/api/trace?format=json&max_points=1&every_steps=5", "max_points: must be an integer within 2..1000000"},
};

TEST(TraceQuery, EachRefusalNamesItsParameter) {
  for (const auto& [target, expected] : kRefused) EXPECT_EQ(refusal(target), expected) << target;
  if (!codec::mat_v73_available()) {
    EXPECT_EQ(refusal("/api/trace?format=mat&mat_version=7.3"), "mat_version: this server's matio has no HDF5, so no MAT v7.3; use 5");
  }
}

class TraceQueryServed : public ServerFixture {};

// The server's answer to a bad query is the parser's refusal, body for body.
TEST_F(TraceQueryServed, TheServerAnswersTheParsersRefusal) {
  start();
  for (const auto& [target, expected] : kRefused) {
    const Reply r = request(port_, "GET", target);
    EXPECT_EQ(r.status, 400) << target;
    std::vector<Error> errors;
    try {
      (void)http::trace_query_from(get(target));
    } catch (const Refusal& e) {
      errors = e.errors();
    }
    EXPECT_EQ(json::parse(r.body, nullptr, false), codec::error_json(errors)) << target;
  }
}

}  // namespace
}  // namespace hstsim::testing_client
