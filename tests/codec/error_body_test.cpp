// The one error body of REST and WebSocket answers (codec::error_json).

#include <gtest/gtest.h>

#include "server/codec/api_codec.hpp"

namespace hstsim::codec {
namespace {

using nlohmann::json;

TEST(ErrorBody, OneErrorHasMessageFieldAndKind) {
  const json j = error_json(Error{ErrorKind::not_found, "id", "no fault with id 9"});
  EXPECT_EQ(j, json::parse(R"({"error": {"message": "no fault with id 9", "field": "id", "kind": "not_found"}})"));
}

TEST(ErrorBody, SeveralMistakesAreAllListedTheFirstAsError) {
  const std::vector<Error> errors = {{ErrorKind::invalid, "dt", "must be > 0"},
                                     {ErrorKind::invalid, "faults[1].motor", "motor 99 out of range 1..16"}};
  const json j = error_json(errors);
  EXPECT_EQ(j["error"]["field"], "dt");
  ASSERT_EQ(j["errors"].size(), 2u);
  EXPECT_EQ(j["errors"][1], json::parse(R"({"message": "motor 99 out of range 1..16", "field": "faults[1].motor", "kind": "invalid"})"));
  EXPECT_FALSE(error_json(std::vector<Error>{errors[0]}).contains("errors"));
}

TEST(ErrorBody, ProtocolRefusalsHaveNoKindAndWebSocketWrapsTheSameBody) {
  const json j = error_json("Content-Type", "send the body as application/json");
  EXPECT_FALSE(j["error"].contains("kind"));
  const json ws = ws_error_message("c7", "gains", error_json(Error{ErrorKind::invalid, "r2", "must be > 0"}));
  EXPECT_EQ(ws["type"], "error");
  EXPECT_EQ(ws["id"], "c7");
  EXPECT_EQ(ws["op"], "gains");
  EXPECT_EQ(ws["error"]["kind"], "invalid");
  EXPECT_FALSE(ws_error_message(nullptr, "", j).contains("op"));
}

}  // namespace
}  // namespace hstsim::codec
