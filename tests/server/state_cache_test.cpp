// GET /api/state from the cache: the body is serialized once per published snapshot and shared,
// and what is served is byte for byte a fresh serialization of the run as it stands, changing
// with every command that changes the run.

#include <gtest/gtest.h>

#include <future>

#include "server/codec/api_codec.hpp"
#include "server/codec/scenario_request.hpp"
#include "server/http/api_context.hpp"
#include "server/http/live_session.hpp"
#include "server/http/state_cache.hpp"
#include "server_fixture.hpp"

namespace hstsim::testing_client {
namespace {

using nlohmann::json;

/// Applies `steps` integrator steps and returns once the snapshot showing them is published.
void step(runtime::SimRunner& runner, std::uint64_t steps) {
  std::promise<bool> done;
  runtime::Control c;
  c.action = runtime::Control::Action::step;
  c.steps = steps;
  ASSERT_TRUE(runner.submit(c, [&done](const runtime::CommandResult& r) { done.set_value(r.ok); }));
  ASSERT_TRUE(done.get_future().get());
}

TEST(StateCache, OneSerializationPerSnapshotEqualToAFreshOne) {
  runtime::SimRunner runner(codec::load_scenario("paper-case2"));
  step(runner, 500);
  http::StateCache cache;
  const auto snap = runner.latest();
  const auto body = cache.body(snap);
  // What the handler served before the cache: the JSON of the snapshot, dumped as every answer.
  EXPECT_EQ(*body, http::json_response(200, codec::state_to_json(*snap)).body);
  EXPECT_EQ(cache.body(snap), body) << "the same snapshot must not be serialized again";

  step(runner, 250);
  const auto next = runner.latest();
  ASSERT_NE(next, snap);
  const auto next_body = cache.body(next);
  EXPECT_NE(*next_body, *body);
  EXPECT_EQ(*next_body, http::StateCache::serialize(*next));
  EXPECT_GT(json::parse(*next_body)["t"].get<double>(), json::parse(*body)["t"].get<double>());
  // An older snapshot (a request that read it before the publication) still gets its own body,
  // and does not replace the newer one in the cache.
  EXPECT_EQ(*cache.body(snap), *body);
  EXPECT_EQ(cache.body(next), next_body);
  runner.stop();
}

// Made where it is published while someone polls: the poll after a publication finds the body
// made (no serialization on the reader's thread) and equal to a fresh one; a session nobody asked
// since its last publication makes nothing.
TEST(StateCache, MadeAtPublicationOnlyWhenTheOneBeforeWasAsked) {
  runtime::SimRunner runner(codec::load_scenario("paper-case2"));
  http::StateCache cache;
  runner.on_publish([&cache](const std::shared_ptr<const runtime::Snapshot>& s) { cache.published(s); });
  step(runner, 100);
  EXPECT_EQ(cache.serializations(), 0u) << "nobody asked: nothing to make";

  const auto first = cache.body(runner.latest());
  ASSERT_EQ(cache.serializations(), 1u);
  step(runner, 50);
  ASSERT_EQ(cache.serializations(), 2u) << "asked before this publication: made as it was published";
  const auto snap = runner.latest();
  const auto body = cache.body(snap);
  EXPECT_EQ(cache.serializations(), 2u) << "the reader must find it made";
  EXPECT_EQ(*body, http::StateCache::serialize(*snap));
  EXPECT_NE(*body, *first);

  step(runner, 50);  // asked (above) before it: made now
  ASSERT_EQ(cache.serializations(), 3u);
  step(runner, 50);  // not asked since the last one: not made
  EXPECT_EQ(cache.serializations(), 3u);
  EXPECT_EQ(*cache.body(runner.latest()), http::StateCache::serialize(*runner.latest()));
  EXPECT_EQ(cache.serializations(), 4u);
  runner.on_publish(nullptr);
  runner.stop();
}

// A request that took snapshot N just before N+1 was published (and made at publication) still
// finds N's body: the cache keeps the newest two, so N is not serialized again on the reader's
// thread.
TEST(StateCache, ASnapshotReadJustBeforeTheNextIsPublishedIsNotMadeAgain) {
  runtime::SimRunner runner(codec::load_scenario("paper-case2"));
  http::StateCache cache;
  runner.on_publish([&cache](const std::shared_ptr<const runtime::Snapshot>& s) { cache.published(s); });
  step(runner, 100);
  const auto n = runner.latest();
  const auto first = cache.answer(n);
  ASSERT_EQ(cache.serializations(), 1u);
  step(runner, 50);  // N+1, made as it is published (N was asked)
  ASSERT_EQ(cache.serializations(), 2u);
  ASSERT_NE(runner.latest(), n);
  const auto again = cache.answer(n);  // the request that took N before the publication
  EXPECT_EQ(cache.serializations(), 2u) << "N's body must still be held, not serialized again";
  EXPECT_EQ(again.shared_body.get(), first.shared_body.get());
  EXPECT_EQ(again.framed.get(), first.framed.get()) << "and its framed answer with it";
  EXPECT_EQ(*cache.body(runner.latest()), http::StateCache::serialize(*runner.latest()));
  EXPECT_EQ(cache.serializations(), 2u);
  // Two back is gone: only the newest two are kept.
  step(runner, 50);
  ASSERT_EQ(cache.serializations(), 3u);
  EXPECT_EQ(*cache.body(n), *first.shared_body);
  EXPECT_EQ(cache.serializations(), 4u);
  runner.on_publish(nullptr);
  runner.stop();
}

// A live session's cache is fed by its runner's publications, and stops being fed when it goes
// (the root's runner outlives the session).
TEST(StateCache, ALiveSessionsCacheIsMadeWhereItsRunnerPublishes) {
  runtime::SimRunner runner(codec::load_scenario("paper-case2"));
  {
    http::LiveSession session(runner, "root", runtime::WallClock::steady());
    const http::StateCache& cache = session.state();
    cache.body(runner.latest());
    ASSERT_EQ(cache.serializations(), 1u);
    step(runner, 20);
    EXPECT_EQ(cache.serializations(), 2u);
    const auto snap = runner.latest();
    EXPECT_EQ(*cache.body(snap), http::StateCache::serialize(*snap));
    EXPECT_EQ(cache.serializations(), 2u);
  }
  step(runner, 20);  // the session's hook is gone: this must not reach a destroyed cache
  runner.stop();
}

class StateOverSockets : public ServerFixture {};

TEST_F(StateOverSockets, ServedBodyIsTheFreshSerializationAndFollowsCommands) {
  start();
  ASSERT_EQ(post("/api/control", {{"action", "step"}, {"steps", 1000}}).status, 200);
  const Reply a = request(port_, "GET", "/api/state");
  const Reply b = request(port_, "GET", "/api/state");
  ASSERT_EQ(a.status, 200);
  EXPECT_EQ(a.headers.at("content-type"), "application/json");
  EXPECT_EQ(a.body, b.body);
  // Paused: nothing is published, so the run as it stands is the snapshot both answers came from.
  EXPECT_EQ(a.body, http::StateCache::serialize(*runner_->latest()));
  EXPECT_EQ(a.headers.at("content-length"), std::to_string(a.body.size()));

  ASSERT_EQ(post("/api/control", {{"action", "step"}, {"steps", 10}}).status, 200);
  const Reply c = request(port_, "GET", "/api/state");
  EXPECT_NE(c.body, a.body);
  EXPECT_EQ(c.body, http::StateCache::serialize(*runner_->latest()));
  EXPECT_EQ(json::parse(c.body)["steps"].get<std::uint64_t>(), json::parse(a.body)["steps"].get<std::uint64_t>() + 10);

  ASSERT_EQ(post("/api/gains", {{"r1", 2.5}}).status, 200);
  const Reply d = request(port_, "GET", "/api/state");
  EXPECT_EQ(d.body, http::StateCache::serialize(*runner_->latest()));
  EXPECT_EQ(json::parse(d.body)["gains"]["r1"], 2.5);
}

}  // namespace
}  // namespace hstsim::testing_client
