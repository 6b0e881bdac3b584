// The Foxglove WebSocket protocol without sockets: the binary messageData layout byte by byte,
// log times in ns, the subprotocol choice, the sample payload against its own schema, and the
// protocol's answers to subscribe, unsubscribe, parameters and bad input, over a real runner.
// (tests/foxglove/foxglove_live.test.mjs drives the real server with the official client.)

#include "server/http/foxglove_protocol.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <condition_variable>
#include <mutex>
#include <nlohmann/json.hpp>

#include "server/codec/api_codec.hpp"
#include "server/codec/foxglove_codec.hpp"
#include "server/codec/preset_library.hpp"

namespace hstsim::http {
namespace {

using nlohmann::json;
namespace fox = codec::foxglove;
using namespace std::chrono_literals;

TEST(FoxgloveCodec, MessageDataIsOpcodeSubscriptionLogTimeThenPayload) {
  const std::string f = fox::message_data(0x01020304u, 0x1122334455667788ull, "{\"t\":1}");
  ASSERT_EQ(f.size(), 1u + 4u + 8u + 7u);
  const unsigned char expected[13] = {0x01, 0x04, 0x03, 0x02, 0x01, 0x88, 0x77, 0x66, 0x55, 0x44, 0x33, 0x22, 0x11};
  for (int i = 0; i < 13; ++i) EXPECT_EQ(static_cast<unsigned char>(f[i]), expected[i]) << "byte " << i;
  EXPECT_EQ(f.substr(13), "{\"t\":1}");
}

TEST(FoxgloveCodec, TimeIsOpcodeTwoThenNanoseconds) {
  const std::string f = fox::time_message(0x0102030405060708ull);
  const unsigned char expected[9] = {0x02, 0x08, 0x07, 0x06, 0x05, 0x04, 0x03, 0x02, 0x01};
  ASSERT_EQ(f.size(), 9u);
  for (int i = 0; i < 9; ++i) EXPECT_EQ(static_cast<unsigned char>(f[i]), expected[i]) << "byte " << i;
}

TEST(FoxgloveCodec, LogTimeIsSimulatedTimeInWholeNanoseconds) {
  EXPECT_EQ(fox::time_ns(0.0), 0u);
  EXPECT_EQ(fox::time_ns(0.1), 100000000u);
  EXPECT_EQ(fox::time_ns(1.5), 1500000000u);
  EXPECT_EQ(fox::time_ns(809.04), 809040000000u);
  EXPECT_EQ(fox::time_ns(-1.0), 0u);
  EXPECT_EQ(fox::time_ns(std::nan("")), 0u);
}

TEST(FoxgloveCodec, AnswersWithTheFoxgloveSubprotocolOffered) {
  EXPECT_EQ(fox::pick_subprotocol("foxglove.websocket.v1"), "foxglove.websocket.v1");
  EXPECT_EQ(fox::pick_subprotocol("foxglove.sdk.v1"), "foxglove.sdk.v1");
  EXPECT_EQ(fox::pick_subprotocol("chat, foxglove.websocket.v1"), "foxglove.websocket.v1");
  EXPECT_EQ(fox::pick_subprotocol("foxglove.websocket.v1,foxglove.sdk.v1"), "foxglove.sdk.v1");
  EXPECT_EQ(fox::pick_subprotocol(""), "");
  EXPECT_EQ(fox::pick_subprotocol("foxglove.websocket.v2"), "");
  EXPECT_EQ(fox::pick_subprotocol("xfoxglove.sdk.v1"), "");
}

TEST(FoxgloveCodec, SamplePayloadHasEveryFieldItsSchemaRequiresAndNullForNaN) {
  LightSample s;
  for (int k = 0; k < LightSample::kChannels; ++k) s.c[k] = k + 0.5;
  s.c[LightSample::v2] = std::nan("");
  s.c[LightSample::healthy_est] = std::nan("");
  const json p = json::parse(fox::sample_payload(s, 2));
  const json schema = fox::sample_schema();
  for (const auto& name : schema["required"]) EXPECT_TRUE(p.contains(name.get<std::string>())) << name;
  for (const auto& [name, prop] : schema["properties"].items()) EXPECT_TRUE(p.contains(name)) << name << " is described but not sent";
  for (const auto& name : schema["properties"]["estimates"]["required"]) EXPECT_TRUE(p["estimates"].contains(name.get<std::string>())) << name;
  EXPECT_EQ(p["t"], s.c[LightSample::t]);
  EXPECT_EQ(p["e_v"], s.c[LightSample::ev]);
  EXPECT_EQ(p["x_m"], s.c[LightSample::xm]);
  EXPECT_EQ(p["F"], s.c[LightSample::F]);
  EXPECT_TRUE(p["V2"].is_null());
  EXPECT_TRUE(p["estimates"]["healthy"].is_null());
  EXPECT_EQ(p["estimates"]["rho"], s.c[LightSample::rho_h]);
  EXPECT_EQ(p["estimates"]["xi"], json::array({s.c[LightSample::xi0], s.c[LightSample::xi0 + 1]}));
}

TEST(FoxgloveCodec, ParametersBecomeAGainsBodyOrANamedError) {
  EXPECT_EQ(fox::gains_body_from_parameters(json::parse(R"([{"name":"k1","value":0.5,"type":"float64"},{"name":"switching","value":"tanh"}])")),
            json::parse(R"({"k1":0.5,"switching":"tanh"})"));
  auto error_of = [](const char* text) {
    try {
      fox::gains_body_from_parameters(json::parse(text));
    } catch (const codec::CodecError& e) {
      return e.path();
    }
    return std::string("no error");
  };
  EXPECT_EQ(error_of(R"({"k1":1})"), "parameters");
  EXPECT_EQ(error_of(R"([{"value":1}])"), "parameters[0].name");
  EXPECT_EQ(error_of(R"([{"name":"k1","value":1},{"name":"k2"}])"), "parameters[1].value");
}

/// The connection as the protocol sees it: collects what is sent later, from any thread.
class FakePeer : public WsPeer {
 public:
  void send_control(WsFrame frame) override {
    std::lock_guard lk(mu_);
    frames_.push_back(json::parse(*frame.data));
    cv_.notify_all();
  }
  std::vector<json> wait_for(std::size_t n) {
    std::unique_lock lk(mu_);
    cv_.wait_for(lk, 20s, [&] { return frames_.size() >= n; });
    return frames_;
  }

 private:
  std::mutex mu_;
  std::condition_variable cv_;
  std::vector<json> frames_;
};

class FoxgloveProtocolTest : public ::testing::Test {
 protected:
  void SetUp() override {
    runner_ = std::make_unique<runtime::SimRunner>(codec::load_scenario("paper-case2"), runtime::RunnerOptions{});
    protocol_ = std::make_unique<FoxgloveProtocol>(*runner_, "42");
    WsOutput out;
    protocol_->open(peer_, out);
    ASSERT_EQ(out.control.size(), 2u);
    info_ = json::parse(*out.control[0].data);
    advertise_ = json::parse(*out.control[1].data);
  }

  /// The JSON answers to one client message.
  std::vector<json> say(const std::string& text) {
    WsOutput out;
    protocol_->message(text, false, out);
    EXPECT_TRUE(out.stream.empty());
    std::vector<json> answers;
    for (const WsFrame& f : out.control) {
      EXPECT_FALSE(f.binary);
      answers.push_back(json::parse(*f.data));
    }
    return answers;
  }

  json gains() const {
    auto s = runner_->latest();
    return codec::gains_to_json(s->controller, s->bounds);
  }

  std::unique_ptr<runtime::SimRunner> runner_;
  std::shared_ptr<FakePeer> peer_ = std::make_shared<FakePeer>();
  std::unique_ptr<FoxgloveProtocol> protocol_;
  json info_, advertise_;
};

TEST_F(FoxgloveProtocolTest, OpensWithServerInfoThenBothChannels) {
  EXPECT_EQ(info_["op"], "serverInfo");
  EXPECT_EQ(info_["sessionId"], "42");
  EXPECT_EQ(info_["capabilities"], json::array({"time", "parameters", "parametersSubscribe"}));
  EXPECT_EQ(advertise_["op"], "advertise");
  ASSERT_EQ(advertise_["channels"].size(), 2u);
  for (const json& c : advertise_["channels"]) {
    EXPECT_EQ(c["encoding"], "json");
    EXPECT_EQ(c["schemaEncoding"], "jsonschema");
    EXPECT_EQ(json::parse(c["schema"].get<std::string>())["type"], "object");
  }
}

TEST_F(FoxgloveProtocolTest, SubscribedChannelsGetTheirMessagesStampedUntilUnsubscribed) {
  Broadcast b;
  b.samples = {{1000, "{\"t\":1e-6}"}, {2000, "{\"t\":2e-6}"}};
  b.event_payloads = {{1500, "{\"kind\":\"speed\"}"}};
  WsOutput none;
  protocol_->broadcast(b, none);
  ASSERT_EQ(none.stream.size(), 1u) << "before a subscription only the clock";
  EXPECT_EQ(*none.stream[0].data, fox::time_message(2000));
  EXPECT_TRUE(none.control.empty());

  EXPECT_TRUE(say(R"({"op":"subscribe","subscriptions":[{"id":7,"channelId":1},{"id":9,"channelId":2}]})").empty());
  WsOutput out;
  protocol_->broadcast(b, out);
  ASSERT_EQ(out.stream.size(), 3u);
  EXPECT_EQ(*out.stream[1].data, fox::message_data(7, 2000, "{\"t\":2e-6}"));
  EXPECT_EQ(*out.stream[2].data, fox::time_message(2000)) << "the clock after the messages";
  EXPECT_TRUE(out.stream[0].binary);
  ASSERT_EQ(out.control.size(), 1u) << "events go in the lane that is never dropped";
  EXPECT_EQ(*out.control[0].data, fox::message_data(9, 1500, "{\"kind\":\"speed\"}"));

  EXPECT_TRUE(say(R"({"op":"unsubscribe","subscriptionIds":[7]})").empty());
  WsOutput after;
  protocol_->broadcast(b, after);
  EXPECT_EQ(after.stream.size(), 1u) << "the clock only";
  EXPECT_EQ(after.control.size(), 1u);
  const std::vector<json> warn = say(R"({"op":"unsubscribe","subscriptionIds":[7]})");
  ASSERT_EQ(warn.size(), 1u);
  EXPECT_EQ(warn[0]["level"], 1);
}

TEST_F(FoxgloveProtocolTest, BadMessagesGetAnErrorStatusAndChangeNothing) {
  for (const char* bad : {"not json", "[1]", R"({"no":"op"})", R"({"op":"advertise","channels":[]})",
                          R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":3}]})",
                          R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":1},{"id":1,"channelId":2}]})",
                          R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})",
                          R"({"op":"getParameters"})"}) {
    const std::vector<json> a = say(bad);
    ASSERT_EQ(a.size(), 1u) << bad;
    EXPECT_EQ(a[0]["op"], "status") << bad;
    EXPECT_EQ(a[0]["level"], 2) << bad;
    EXPECT_FALSE(a[0]["message"].get<std::string>().empty()) << bad;
  }
  EXPECT_TRUE(protocol_->subscriptions().empty()) << "a refused subscribe subscribes nothing, not even its valid part";
  WsOutput out;
  protocol_->message("\x01\x02", true, out);
  ASSERT_EQ(out.control.size(), 1u);
  EXPECT_EQ(json::parse(*out.control[0].data)["level"], 2);
}

TEST_F(FoxgloveProtocolTest, ParametersAreTheGainsAndABadValueIsRefusedUnchanged) {
  const json before = gains();
  const std::vector<json> all = say(R"({"op":"getParameters","parameterNames":[],"id":"a"})");
  ASSERT_EQ(all.size(), 1u);
  EXPECT_EQ(all[0]["id"], "a");
  EXPECT_EQ(all[0]["parameters"].size(), before.size());
  const std::vector<json> two = say(R"({"op":"getParameters","parameterNames":["k1","switching","nope"]})");
  ASSERT_EQ(two[0]["parameters"].size(), 2u);
  EXPECT_EQ(two[0]["parameters"][0], json({{"name", "k1"}, {"value", before["k1"]}, {"type", "float64"}}));
  EXPECT_EQ(two[0]["parameters"][1], json({{"name", "switching"}, {"value", "sign"}}));
  EXPECT_FALSE(two[0].contains("id"));

  const std::vector<json> refused = say(R"({"op":"setParameters","parameters":[{"name":"k1","value":-1}],"id":"s"})");
  ASSERT_EQ(refused.size(), 2u);
  EXPECT_EQ(refused[0]["level"], 2);
  EXPECT_NE(refused[0]["message"].get<std::string>().find("k1"), std::string::npos) << refused[0];
  EXPECT_EQ(refused[1]["parameters"][0]["value"], before["k1"]);
  EXPECT_EQ(gains(), before);

  EXPECT_TRUE(say(R"({"op":"setParameters","parameters":[{"name":"k1","value":0.25}],"id":"ok"})").empty());
  const std::vector<json> later = peer_->wait_for(1);
  ASSERT_EQ(later.size(), 1u);
  EXPECT_EQ(later[0], json::parse(R"({"op":"parameterValues","id":"ok","parameters":[{"name":"k1","value":0.25,"type":"float64"}]})"));
  EXPECT_EQ(gains()["k1"], 0.25);
}

TEST_F(FoxgloveProtocolTest, ParameterSubscribersGetChangesOfTheirParametersOnly) {
  EXPECT_TRUE(say(R"({"op":"subscribeParameterUpdates","parameterNames":["r2"]})").empty());
  Broadcast b;
  b.gains_changed = runner_->latest();
  WsOutput out;
  protocol_->broadcast(b, out);
  ASSERT_EQ(out.control.size(), 1u);
  const json pv = json::parse(*out.control[0].data);
  EXPECT_EQ(pv["op"], "parameterValues");
  ASSERT_EQ(pv["parameters"].size(), 1u);
  EXPECT_EQ(pv["parameters"][0]["name"], "r2");

  EXPECT_TRUE(say(R"({"op":"unsubscribeParameterUpdates","parameterNames":["r2"]})").empty());
  WsOutput none;
  protocol_->broadcast(b, none);
  EXPECT_TRUE(none.control.empty());
}

}  // namespace
}  // namespace hstsim::http
