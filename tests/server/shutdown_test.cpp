// Shutdown has one owner: run() joins the I/O threads, stop() from another thread signals and
// waits for that join, stop() on an I/O thread (a handler, the signal handler) only signals.
// Before, run() and stop() could both join the same threads from two threads at once; the
// ThreadSanitizer preset runs these tests (ctest --preset tsan -R Shutdown).

#include <gtest/gtest.h>

#include <atomic>
#include <csignal>
#include <thread>
#include <vector>

#include "server/http/api.hpp"
#include "server/codec/scenario_request.hpp"
#include "server_fixture.hpp"

namespace hstsim::testing_client {
namespace {

using namespace std::chrono_literals;

class Shutdown : public ServerFixture {
 protected:
  void SetUp() override {
    ServerFixture::SetUp();
    runner_ = std::make_unique<runtime::SimRunner>(codec::load_scenario("paper-case1"));
  }

  /// A server whose owner thread is in run(): returns once it answers requests.
  void serve_on_owner_thread(bool handle_signals, http::SnapshotService* snapshots = nullptr) {
    server_ = std::make_unique<http::HttpServer>(*runner_, snapshots, options());
    port_ = server_->port();
    owner_ = std::thread([this, handle_signals] {
      server_->run(handle_signals);
      run_returned_ = true;
    });
    // run() has started the I/O threads (and, with signals, registered for them) once this answers.
    for (int i = 0; i < 500 && request(port_, "GET", "/api/health").status != 200; ++i) std::this_thread::sleep_for(10ms);
    ASSERT_EQ(request(port_, "GET", "/api/health").status, 200);
  }

  /// Joins the owner thread; true if run() returned within `limit`.
  bool owner_returns_within(std::chrono::milliseconds limit) {
    for (auto waited = 0ms; !run_returned_ && waited < limit; waited += 10ms) std::this_thread::sleep_for(10ms);
    if (!run_returned_) return false;
    owner_.join();
    return true;
  }

  void TearDown() override {
    if (owner_.joinable()) {
      server_->stop();
      owner_.join();
    }
    ServerFixture::TearDown();
  }

  std::thread owner_;
  std::atomic<bool> run_returned_{false};
};

TEST_F(Shutdown, StopFromOtherThreadsWhileRunJoins) {
  serve_on_owner_thread(false);
  // Several stoppers at once, while the owner is blocked joining: each returns only once the
  // I/O threads are gone, and only the owner joins them.
  std::vector<std::thread> stoppers;
  std::atomic<int> returned{0};
  for (int i = 0; i < 4; ++i)
    stoppers.emplace_back([this, &returned] {
      server_->stop();
      ++returned;
    });
  for (std::thread& t : stoppers) t.join();
  EXPECT_EQ(returned.load(), 4);
  ASSERT_TRUE(owner_returns_within(5000ms));
  EXPECT_EQ(request(port_, "GET", "/api/health").status, 0) << "the server still answers after stop()";
  server_->stop();  // again, after the join: a no-op
}

TEST_F(Shutdown, SignalAndStopAtOnce) {
  serve_on_owner_thread(true);
  // SIGTERM reaches the server's signal handler on an I/O thread, which signals the stop, while
  // another thread calls stop(): one join, by the owner; run() returns.
  std::thread stopper([this] { server_->stop(); });
  ASSERT_EQ(std::raise(SIGTERM), 0);
  stopper.join();
  ASSERT_TRUE(owner_returns_within(5000ms));
  EXPECT_EQ(request(port_, "GET", "/api/health").status, 0);
}

/// A renderer that stops the server from inside the request, that is on an I/O thread.
class StoppingSnapshots : public http::SnapshotService {
 public:
  explicit StoppingSnapshots(std::unique_ptr<http::HttpServer>& server) : server_(server) {}
  bool render(const Request&, Done done) override {
    server_->stop();  // must only signal: joining here would wait for this very thread
    stopped_on_io_thread = true;
    done({}, "stopped");
    return true;
  }
  std::string backend() const override { return "stopping"; }
  std::atomic<bool> stopped_on_io_thread{false};

 private:
  std::unique_ptr<http::HttpServer>& server_;
};

TEST_F(Shutdown, StopOnAnIoThreadOnlySignals) {
  StoppingSnapshots snapshots(server_);
  serve_on_owner_thread(false, &snapshots);
  request(port_, "GET", "/api/snapshot.png?width=64&height=64");  // answered or cut by the stop
  EXPECT_TRUE(snapshots.stopped_on_io_thread.load());
  ASSERT_TRUE(owner_returns_within(5000ms));
  EXPECT_EQ(request(port_, "GET", "/api/health").status, 0);
}

}  // namespace
}  // namespace hstsim::testing_client
