// The export pool is bounded: its workers and its queue full, a job is refused, not piled up; a
// pool being destroyed tells its running jobs to stop and drops the queued ones.

#include <gtest/gtest.h>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "server/http/export_pool.hpp"

namespace hstsim::http {
namespace {

TEST(ExportPool, RefusesBeyondWorkersAndQueue) {
  std::mutex mu;
  std::condition_variable cv;
  bool release = false;
  int started = 0;
  std::atomic<int> finished{0};
  auto blocking = [&](const std::atomic<bool>&) {
    std::unique_lock lk(mu);
    ++started;
    cv.notify_all();
    cv.wait(lk, [&] { return release; });
    ++finished;
  };
  {
    ExportPool pool(2, 2);
    ASSERT_TRUE(pool.submit(blocking));
    ASSERT_TRUE(pool.submit(blocking));
    {
      std::unique_lock lk(mu);
      cv.wait(lk, [&] { return started == 2; });  // both workers busy
    }
    EXPECT_TRUE(pool.submit(blocking));
    EXPECT_TRUE(pool.submit(blocking));
    EXPECT_FALSE(pool.submit(blocking));  // two running, two waiting: full
    {
      std::lock_guard lk(mu);
      release = true;
    }
    cv.notify_all();
    while (finished < 4) std::this_thread::yield();
    EXPECT_TRUE(pool.submit(blocking));  // room again
    while (finished < 5) std::this_thread::yield();
  }
  EXPECT_EQ(finished, 5);
}

TEST(ExportPool, DestructionStopsRunningJobs) {
  std::atomic<bool> running{false}, saw_stop{false};
  {
    ExportPool pool(1, 1);
    ASSERT_TRUE(pool.submit([&](const std::atomic<bool>& stop) {
      running = true;
      while (!stop) std::this_thread::yield();
      saw_stop = true;
    }));
    ASSERT_TRUE(pool.submit([](const std::atomic<bool>&) { FAIL() << "a queued job ran after the pool was destroyed"; }));
    while (!running) std::this_thread::yield();
  }
  EXPECT_TRUE(saw_stop);
}

}  // namespace
}  // namespace hstsim::http
