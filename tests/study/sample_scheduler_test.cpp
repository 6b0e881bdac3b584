// The worker pool: rows reach the sink in sample order whatever order the samples finish in and
// however many workers run them; a stop keeps every finished row, sorted; a second call with
// the done samples skipped completes the table.

#include <gtest/gtest.h>

#include <map>
#include <mutex>

#include "server/study/results_table.hpp"
#include "server/study/sample_scheduler.hpp"
#include "study_fixture.hpp"

namespace hstsim::study {
namespace {

/// Samples of very different lengths (1 s or 40 s), so that they finish out of order.
CampaignSpec uneven_spec(std::uint64_t n) {
  CampaignSpec s = test::small_spec(n);
  s.vary.push_back(parse_vary_argument("duration=choice(1, 40)"));
  s.duration.reset();
  return s;
}

struct Collected {
  std::vector<std::uint64_t> order;
  std::string text;
};

Collected run_all(const Campaign& c, const Shard& shard, int jobs, std::size_t window, const std::vector<bool>* done = nullptr,
                  const std::atomic<bool>* stop = nullptr, const std::function<void(const Progress&)>& progress = {}) {
  Collected out;
  ScheduleRequest r;
  r.campaign = &c;
  r.shard = shard;
  r.jobs = jobs;
  r.window = window;
  r.done = done;
  r.stop = stop;
  r.on_progress = progress;
  const ScheduleOutcome o = run_samples(r, [&](std::uint64_t s, const std::string& rows) {
    out.order.push_back(s);
    out.text += rows;
  });
  EXPECT_TRUE(o.error.empty()) << o.error;
  return out;
}

TEST(SampleScheduler, RowsArriveInSampleOrderWhateverTheJobsAndTheWindow) {
  const Campaign c(uneven_spec(40));
  const Collected one = run_all(c, {}, 1, 0);
  ASSERT_EQ(one.order.size(), 40u);
  for (std::uint64_t i = 0; i < 40; ++i) EXPECT_EQ(one.order[i], i);
  for (int jobs : {2, 4})
    for (std::size_t window : {1u, 3u, 0u}) {
      const Collected many = run_all(c, {}, jobs, window);
      EXPECT_EQ(many.order, one.order) << jobs << " jobs, window " << window;
      EXPECT_EQ(many.text, one.text) << jobs << " jobs, window " << window;
    }
}

TEST(SampleScheduler, AShardRunsItsOwnSamplesInOrder) {
  const Campaign c(uneven_spec(23));
  const Collected s = run_all(c, {2, 5}, 3, 0);
  EXPECT_EQ(s.order, (std::vector<std::uint64_t>{2, 7, 12, 17, 22}));
}

TEST(SampleScheduler, AStopKeepsEveryFinishedRowSortedAndTheRestCanBeRunLater) {
  const Campaign c(uneven_spec(40));
  const Collected whole = run_all(c, {}, 1, 0);
  std::atomic<bool> stop{false};
  Progress last;
  const Collected part = run_all(c, {}, 3, 0, nullptr, &stop, [&](const Progress& p) {
    last = p;
    if (p.ran == 9) stop.store(true);
  });
  ASSERT_GE(part.order.size(), 1u);
  ASSERT_LT(part.order.size(), 40u);
  EXPECT_TRUE(std::is_sorted(part.order.begin(), part.order.end()));
  // Whatever was kept is exactly what the uninterrupted run wrote for those samples.
  std::map<std::uint64_t, std::string> rows;
  std::size_t pos = 0;
  for (std::uint64_t s : part.order) {
    const std::size_t end = part.text.find('\n', pos);
    rows[s] = part.text.substr(pos, end - pos + 1);
    pos = end + 1;
  }
  std::vector<bool> done(40, false);
  for (auto& [s, r] : rows) {
    done[s] = true;
    EXPECT_NE(whole.text.find(r), std::string::npos) << "sample " << s;
  }
  // The rest, with the done ones skipped: together, the whole table.
  const Collected rest = run_all(c, {}, 2, 0, &done);
  for (std::uint64_t s : rest.order) EXPECT_FALSE(done[s]) << "sample " << s << " ran twice";
  EXPECT_EQ(part.order.size() + rest.order.size(), 40u);
  EXPECT_EQ(last.total, 40u);
}

TEST(SampleScheduler, ProgressCountsDoneFailedAndTotal) {
  const Campaign c(test::small_spec(20));
  std::vector<Progress> seen;
  std::mutex m;
  run_all(c, {}, 2, 0, nullptr, nullptr, [&](const Progress& p) {
    std::lock_guard lock(m);
    seen.push_back(p);
  });
  ASSERT_EQ(seen.size(), 20u);
  EXPECT_EQ(seen.back().done, 20u);
  EXPECT_EQ(seen.back().ran, 20u);
  EXPECT_EQ(seen.back().total, 20u);
  std::uint64_t invalid = 0;
  for (std::uint64_t i = 0; i < 20; ++i) invalid += c.draws(i)[1] == 17;
  EXPECT_EQ(seen.back().failed, invalid);
}

TEST(SampleScheduler, ASinkFailureStopsTheRunAndIsReported) {
  const Campaign c(test::small_spec(20));
  ScheduleRequest r;
  r.campaign = &c;
  r.jobs = 2;
  int writes = 0;
  const ScheduleOutcome o = run_samples(r, [&](std::uint64_t, const std::string&) {
    if (++writes == 3) throw std::runtime_error("cannot write results.csv: No space left on device");
  });
  EXPECT_EQ(o.error, "cannot write results.csv: No space left on device");
  EXPECT_TRUE(o.interrupted);
  EXPECT_EQ(writes, 3);
}

}  // namespace
}  // namespace hstsim::study
