// The Foxglove WebSocket protocol without sockets: the binary messageData layout byte by byte,
// log times in ns, the subprotocol choice, the sample payload against its own schema, and the
// protocol's answers to subscribe, unsubscribe, parameters and bad input, over a real runner.
// (tests/foxglove/foxglove_live.test.mjs drives the real server with the official client.)

#include "server/http/foxglove_protocol.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <condition_variable>
#include <future>
#include <mutex>
#include <optional>
#include <set>
#include <nlohmann/json.hpp>

#include "server/codec/api_codec.hpp"
#include "server/codec/foxglove_codec.hpp"
#include "server/codec/scenario_request.hpp"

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

TEST(FoxgloveCodec, ARunSampleIsItsSchemaWithNullOnceTheRunHasEnded) {
  LightSample s;
  for (int k = 0; k < LightSample::kChannels; ++k) s.c[k] = k + 0.25;
  const json schema = fox::run_sample_schema();
  EXPECT_EQ(schema["title"], "hstsim.RunSample");
  const json p = json::parse(fox::run_sample_payload(s));
  ASSERT_EQ(p.size(), schema["properties"].size()) << p;
  for (const auto& [name, prop] : schema["properties"].items()) EXPECT_TRUE(p.contains(name)) << name;
  for (const auto& name : schema["required"]) EXPECT_TRUE(p.contains(name.get<std::string>())) << name;
  EXPECT_EQ(p, json({{"t", s.c[LightSample::t]}, {"e", s.c[LightSample::e]}, {"e_v", s.c[LightSample::ev]}, {"F", s.c[LightSample::F]}}));
  // A run that has ended: its row is NaN but for t (StreamBatch::runs).
  LightSample ended;
  ended.c.fill(std::nan(""));
  ended.c[LightSample::t] = 12.5;
  EXPECT_EQ(json::parse(fox::run_sample_payload(ended)), json::parse(R"({"t":12.5,"e":null,"e_v":null,"F":null})"));
  EXPECT_EQ(fox::run_topic("fixed_gain"), "/hstsim/runs/fixed_gain/samples");
}

TEST(FoxgloveCodec, ParametersBecomeAGainsBodyOrANamedError) {
  EXPECT_EQ(fox::gains_body_from_parameters(json::parse(R"([{"name":"k1","value":0.5,"type":"float64"},{"name":"switching","value":"tanh"}])")),
            json::parse(R"({"k1":0.5,"switching":"tanh"})"));
  auto error_of = [](const char* text) {
    try {
      fox::gains_body_from_parameters(json::parse(text));
    } catch (const Refusal& e) {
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
  b.events = {{1, 1500, std::make_shared<const std::string>("{\"kind\":\"speed\"}")}};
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

/// A comparison's runs in the protocol: a channel each, with the runner loaded as `hstsim serve
/// --compare adaptive,fixed_gain,pid` loads it.
class FoxgloveCompareTest : public FoxgloveProtocolTest {
 protected:
  void SetUp() override {
    runner_ = std::make_unique<runtime::SimRunner>(codec::load_scenario("paper-case2"), runtime::RunnerOptions{});
    load({"adaptive", "fixed_gain", "pid"});
    protocol_ = std::make_unique<FoxgloveProtocol>(*runner_, "42");
    WsOutput out;
    protocol_->open(peer_, out);
    ASSERT_EQ(out.control.size(), 2u);
    advertise_ = json::parse(*out.control[1].data);
  }

  void load(const std::vector<std::string>& kinds) {
    runtime::LoadScenario l{codec::load_scenario("paper-case2"), {}};
    for (const std::string& k : kinds) {
      Scenario sc = l.scenario;
      sc.controller.kind = k == "pid" ? ControllerKind::pid : k == "fixed_gain" ? ControllerKind::fixed_gain : ControllerKind::adaptive;
      l.compare.push_back({k, sc});
    }
    std::promise<bool> done;
    auto f = done.get_future();
    ASSERT_TRUE(runner_->submit(std::move(l), [&](const runtime::CommandResult& r) { done.set_value(r.ok); }));
    ASSERT_EQ(f.wait_for(20s), std::future_status::ready);
    ASSERT_TRUE(f.get());
  }

  /// The channel advertised for `topic`, or null.
  static json channel_of(const json& advertise, const std::string& topic) {
    for (const json& c : advertise["channels"])
      if (c["topic"] == topic) return c;
    return nullptr;
  }

  /// A tick of the runs `runs` at the runner's snapshot (or `version`), each run one row whose
  /// payload names it.
  Broadcast tick(const std::vector<std::string>& runs, std::optional<std::uint64_t> version = {}) {
    Broadcast b;
    b.version = version ? *version : runner_->latest()->version;
    b.runs = runs;
    b.samples = {{1000, "{\"t\":1e-6}"}};
    for (const std::string& r : runs) b.run_samples.push_back({{1000, "{\"run\":\"" + r + "\"}"}});
    return b;
  }

  /// Each JSON control frame of `out`, in order.
  static std::vector<json> control_json(const WsOutput& out) {
    std::vector<json> v;
    for (const WsFrame& f : out.control)
      if (!f.binary) v.push_back(json::parse(*f.data));
    return v;
  }

  /// The payloads `out` streams on subscription `sub`.
  static std::vector<std::string> stream_of(const WsOutput& out, std::uint32_t sub) {
    std::vector<std::string> v;
    for (const WsFrame& f : out.stream) {
      const std::string& d = *f.data;
      if (d[0] != '\x01') continue;
      std::uint32_t id = 0;
      for (int i = 0; i < 4; ++i) id |= static_cast<std::uint32_t>(static_cast<unsigned char>(d[1 + i])) << (8 * i);
      if (id == sub) v.push_back(d.substr(13));
    }
    return v;
  }
};

TEST_F(FoxgloveCompareTest, OpensWithAChannelPerRunBesideSamplesAndEvents) {
  ASSERT_EQ(advertise_["channels"].size(), 5u) << advertise_;
  EXPECT_EQ(advertise_["channels"][0]["topic"], "/hstsim/samples");
  EXPECT_EQ(advertise_["channels"][1]["topic"], "/hstsim/events");
  std::set<std::uint32_t> ids;
  for (const char* run : {"adaptive", "fixed_gain", "pid"}) {
    const json c = channel_of(advertise_, std::string("/hstsim/runs/") + run + "/samples");
    ASSERT_TRUE(c.is_object()) << run << " in " << advertise_;
    EXPECT_EQ(c["schemaName"], "hstsim.RunSample");
    EXPECT_EQ(c["encoding"], "json");
    EXPECT_EQ(c["schemaEncoding"], "jsonschema");
    EXPECT_EQ(json::parse(c["schema"].get<std::string>()), fox::run_sample_schema());
    EXPECT_EQ(protocol_->run_channels().at(run), c["id"].get<std::uint32_t>());
    ids.insert(c["id"].get<std::uint32_t>());
  }
  EXPECT_EQ(ids, (std::set<std::uint32_t>{3, 4, 5}));
}

TEST_F(FoxgloveCompareTest, EachRunsChannelCarriesItsRowsAndFollowsTheRunsLoaded) {
  const std::uint32_t adaptive = protocol_->run_channels().at("adaptive");
  const std::uint32_t fixed = protocol_->run_channels().at("fixed_gain");
  const std::uint32_t pid = protocol_->run_channels().at("pid");
  EXPECT_TRUE(say(R"({"op":"subscribe","subscriptions":[{"id":10,"channelId":)" + std::to_string(fixed) +
                  R"(},{"id":11,"channelId":)" + std::to_string(pid) + R"(},{"id":12,"channelId":1}]})")
                  .empty());
  WsOutput out;
  protocol_->broadcast(tick({"adaptive", "fixed_gain", "pid"}), out);
  EXPECT_TRUE(out.control.empty()) << "the same runs: nothing to advertise";
  EXPECT_EQ(stream_of(out, 10), std::vector<std::string>{R"({"run":"fixed_gain"})"});
  EXPECT_EQ(stream_of(out, 11), std::vector<std::string>{R"({"run":"pid"})"});
  EXPECT_EQ(stream_of(out, 12), std::vector<std::string>{R"({"t":1e-6})"});
  EXPECT_EQ(*out.stream[0].data, fox::message_data(10, 1000, R"({"run":"fixed_gain"})")) << "stamped with the row's time";

  // A snapshot older than the one the connection opened with says nothing about the runs.
  WsOutput stale;
  protocol_->broadcast(tick({}, 0), stale);
  EXPECT_TRUE(stale.control.empty());
  EXPECT_EQ(protocol_->run_channels().size(), 3u);

  // fixed_gain leaves the comparison: its channel is unadvertised and its subscription ends.
  load({"adaptive", "pid"});
  WsOutput fewer;
  protocol_->broadcast(tick({"adaptive", "pid"}), fewer);
  ASSERT_EQ(control_json(fewer), std::vector<json>{json({{"op", "unadvertise"}, {"channelIds", {fixed}}})});
  EXPECT_EQ(protocol_->subscriptions(), (std::map<std::uint32_t, std::uint32_t>{{11, pid}, {12, fox::kSampleChannel}}));
  EXPECT_TRUE(stream_of(fewer, 10).empty());
  EXPECT_EQ(stream_of(fewer, 11), std::vector<std::string>{R"({"run":"pid"})"}) << "pid's channel stays, subscribed";
  const std::vector<json> refused =
      say(R"({"op":"subscribe","subscriptions":[{"id":13,"channelId":)" + std::to_string(fixed) + "}]}");
  ASSERT_EQ(refused.size(), 1u);
  EXPECT_EQ(refused[0]["level"], 2);
  EXPECT_NE(refused[0]["message"].get<std::string>().find("no channel " + std::to_string(fixed)), std::string::npos) << refused[0];

  // A plain scenario: every run's channel goes, /hstsim/samples stays.
  load({});
  WsOutput plain;
  protocol_->broadcast(tick({}), plain);
  ASSERT_EQ(control_json(plain).size(), 1u);
  EXPECT_EQ(control_json(plain)[0], json({{"op", "unadvertise"}, {"channelIds", {adaptive, pid}}}));
  EXPECT_EQ(protocol_->subscriptions(), (std::map<std::uint32_t, std::uint32_t>{{12, fox::kSampleChannel}}));
  EXPECT_TRUE(protocol_->run_channels().empty());
  EXPECT_EQ(stream_of(plain, 12).size(), 1u);

  // A comparison again: new channels with new ids (an id is never another run's on a connection).
  load({"pid", "adaptive"});
  WsOutput again;
  protocol_->broadcast(tick({"pid", "adaptive"}), again);
  const std::vector<json> adv = control_json(again);
  ASSERT_EQ(adv.size(), 1u);
  EXPECT_EQ(adv[0]["op"], "advertise");
  ASSERT_EQ(adv[0]["channels"].size(), 2u);
  EXPECT_EQ(adv[0]["channels"][0]["topic"], "/hstsim/runs/pid/samples");
  EXPECT_EQ(adv[0]["channels"][0]["id"], 6);
  EXPECT_EQ(adv[0]["channels"][1]["topic"], "/hstsim/runs/adaptive/samples");
  EXPECT_EQ(adv[0]["channels"][1]["id"], 7);
  EXPECT_EQ(adv[0]["channels"][1]["schemaName"], "hstsim.RunSample");
  EXPECT_TRUE(say(R"({"op":"subscribe","subscriptions":[{"id":10,"channelId":7}]})").empty());
  WsOutput next;
  protocol_->broadcast(tick({"pid", "adaptive"}), next);
  EXPECT_TRUE(next.control.empty());
  EXPECT_EQ(stream_of(next, 10), std::vector<std::string>{R"({"run":"adaptive"})"});
}

}  // namespace
}  // namespace hstsim::http
