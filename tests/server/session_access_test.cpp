// Who may do what with a session, decided by one rule (session_access) for REST, the dashboard's
// WebSocket and Foxglove: the whole table of root and created sessions, operator token or none,
// the session's own token, another, none, in the header or the query.

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "server/codec/scenario_request.hpp"
#include "server/http/api_context.hpp"
#include "server/http/live_session.hpp"
#include "server/http/request_guard.hpp"

namespace hstsim::http {
namespace {

using Right = SessionAccess::Right;

HttpRequest with_bearer(const std::string& token) {
  HttpRequest r;
  r.method = "POST";
  if (!token.empty()) r.add_header("Authorization", "Bearer " + token);
  return r;
}

HttpRequest with_query(const std::string& token) {
  HttpRequest r;
  r.method = "GET";
  r.query["token"] = token;
  return r;
}

RequestGuard guard(std::string operator_token) {
  GuardOptions o;
  o.token = std::move(operator_token);
  return RequestGuard(o);
}

class SessionAccessTest : public ::testing::Test {
 protected:
  runtime::SimRunner root_runner{codec::load_scenario("paper-case1")};
  LiveSession root{root_runner, "root", runtime::WallClock::steady()};
  LiveSession created{"0123abcd", "own-token", std::make_unique<runtime::SimRunner>(codec::load_scenario("paper-case1")),
                      runtime::WallClock::steady()};
};

TEST_F(SessionAccessTest, TheRootSessionIsEveryonesWithoutAnOperatorToken) {
  const RequestGuard g = guard("");
  EXPECT_EQ(session_access(g, with_bearer(""), root, false).right, Right::steer);
  EXPECT_EQ(session_access(g, with_bearer("anything"), root, false).right, Right::steer);
  EXPECT_FALSE(steering_refusal(g, with_bearer(""), root));
}

TEST_F(SessionAccessTest, TheRootSessionWithAnOperatorTokenIsTheOperatorsOnly) {
  const RequestGuard g = guard("op");
  EXPECT_EQ(session_access(g, with_bearer("op"), root, false).right, Right::steer);
  const SessionAccess none = session_access(g, with_bearer(""), root, true);
  EXPECT_EQ(none.right, Right::refused) << "not even to watch";
  EXPECT_EQ(none.status, 401);
  EXPECT_EQ(session_access(g, with_bearer("own-token"), root, false).right, Right::refused);
  // The query counts only where it is allowed (WebSocket upgrades).
  EXPECT_EQ(session_access(g, with_query("op"), root, true).right, Right::steer);
  EXPECT_EQ(session_access(g, with_query("op"), root, false).right, Right::refused);
}

TEST_F(SessionAccessTest, ACreatedSessionIsSteeredByItsTokenOrTheOperatorsAndWatchedByAnyone) {
  const RequestGuard g = guard("op");
  EXPECT_EQ(session_access(g, with_bearer("own-token"), created, false).right, Right::steer);
  EXPECT_EQ(session_access(g, with_bearer("op"), created, false).right, Right::steer);
  EXPECT_EQ(session_access(g, with_query("own-token"), created, true).right, Right::steer);
  const SessionAccess watcher = session_access(g, with_bearer(""), created, false);
  EXPECT_EQ(watcher.right, Right::watch);
  EXPECT_EQ(watcher.status, 401);
  const SessionAccess other = session_access(g, with_bearer("someone-elses"), created, false);
  EXPECT_EQ(other.right, Right::refused);
  EXPECT_EQ(other.status, 403);
  // Without an operator token, the session's own token is still the only one that steers it.
  EXPECT_EQ(session_access(guard(""), with_bearer(""), created, false).right, Right::watch);
  EXPECT_EQ(session_access(guard(""), with_bearer("op"), created, false).right, Right::refused);
}

TEST_F(SessionAccessTest, AStateChangingRequestThatMayNotSteerIsRefusedAsTheRuleSays) {
  const RequestGuard g = guard("op");
  EXPECT_FALSE(steering_refusal(g, with_bearer("own-token"), created));
  const std::optional<HttpResponse> watcher = steering_refusal(g, with_bearer(""), created);
  ASSERT_TRUE(watcher);
  EXPECT_EQ(watcher->status, 401);
  EXPECT_TRUE(std::any_of(watcher->headers.begin(), watcher->headers.end(),
                          [](const auto& h) { return h.first == "WWW-Authenticate" && h.second == "Bearer"; }));
  const std::optional<HttpResponse> other = steering_refusal(g, with_bearer("someone-elses"), created);
  ASSERT_TRUE(other);
  EXPECT_EQ(other->status, 403);
  EXPECT_NE(other->body.find("does not steer this session"), std::string::npos) << other->body;
}

}  // namespace
}  // namespace hstsim::http
