#include "engine/runtime/session_recorder.hpp"

#include <algorithm>
#include <cmath>

namespace hstsim::runtime {

namespace {

constexpr std::size_t kStreamCap = 200000;  // samples kept for dashboards if nobody takes them
constexpr std::size_t kHandOver = 4096;     // records held before they are handed over

/// The rows of `runs` (each row for row at the same times) that a batch keeps: all of them if
/// they fit in `cap`, else per group the rows where each run's e is lowest and highest (in time
/// order), so that a dashboard still sees every run's spikes. One run keeps at most `cap`.
void peak_rows(const std::vector<std::vector<LightSample>>& runs, std::size_t cap, std::vector<std::size_t>& out) {
  out.clear();
  const std::size_t n = runs.front().size();
  if (n <= cap) {
    for (std::size_t i = 0; i < n; ++i) out.push_back(i);
    return;
  }
  const std::size_t groups = cap / 2;
  for (std::size_t g = 0; g < groups; ++g) {
    const std::size_t a = n * g / groups, z = n * (g + 1) / groups;
    const std::size_t first = out.size();
    for (const std::vector<LightSample>& in : runs) {
      std::size_t lo = a, hi = a;
      for (std::size_t i = a; i < z; ++i) {
        if (in[i].c[LightSample::e] < in[lo].c[LightSample::e]) lo = i;
        if (in[i].c[LightSample::e] > in[hi].c[LightSample::e]) hi = i;
      }
      out.push_back(lo);
      out.push_back(hi);
    }
    std::sort(out.begin() + static_cast<std::ptrdiff_t>(first), out.end());
    out.erase(std::unique(out.begin() + static_cast<std::ptrdiff_t>(first), out.end()), out.end());
  }
}

LightSample ended_row(double t) {
  LightSample s;
  s.c.fill(kNaN);
  s.c[LightSample::t] = t;
  return s;
}

}  // namespace

void SessionRecorder::on_start(SessionStepper& s) {
  {
    std::lock_guard lk(mu_);
    info_ = s.info();
    log_.clear();
    if (histories_.size() != s.size()) histories_.assign(s.size(), HistoryStore(history_options_));
    for (HistoryStore& h : histories_) h.clear();
    streams_.resize(s.size());
    for (std::vector<LightSample>& st : streams_) st.clear();
  }
  tracks_.assign(s.size(), Track{});
  pending_stream_.assign(s.size(), {});
  for (std::size_t k = 0; k < s.size(); ++k) record(s, k);
  record_stream_row(s.time());
  flush();
}

void SessionRecorder::on_point(SessionStepper& s, std::size_t k) { tracks_[k].fresh = record(s, k); }

void SessionRecorder::on_round(SessionStepper& s, std::size_t lead) {
  if (tracks_[lead].fresh) record_stream_row(s.sim(lead).time());
}

bool SessionRecorder::record(SessionStepper& s, std::size_t k) {
  Track& tr = tracks_[k];
  const double t = s.sim(k).time();
  const double dt = history_options_.interval;
  if (t < tr.next_t - 1e-9 * dt) return false;
  s.sim(k).light_sample(tr.light);
  s.monitor(k).annotate(tr.light);
  tr.pending.push_back(tr.light);
  tr.last_t = t;
  tr.next_t = (std::floor(t / dt + 1e-6) + 1.0) * dt;
  // Hand over in small pieces: a long step command must not hold megabytes here and then the
  // readers' lock while it copies them.
  if (tr.pending.size() >= kHandOver) flush();
  return true;
}

void SessionRecorder::record_stream_row(double t) {
  if (tracks_.size() == 1) return;  // one run's rows are its history records (flush)
  for (std::size_t k = 0; k < tracks_.size(); ++k)
    pending_stream_[k].push_back(tracks_[k].last_t == t ? tracks_[k].light : ended_row(t));
}

void SessionRecorder::on_command(SessionStepper& s, const ScheduledCommand& logged) {
  // A replay applies a scheduled command in the boundary before it samples, so the sample at a
  // command's instant is the state after it; the history must say the same.
  std::vector<std::size_t> handed_over;  // runs whose record at this instant the readers have
  for (std::size_t k = 0; k < tracks_.size(); ++k) {
    Track& tr = tracks_[k];
    if (s.sim(k).time() != tr.last_t) continue;
    s.sim(k).light_sample(tr.light);
    s.monitor(k).annotate(tr.light);
    std::vector<LightSample>& rows = pending_stream_[k];
    if (!rows.empty() && rows.back().c[LightSample::t] == tr.last_t) rows.back() = tr.light;
    if (!tr.pending.empty()) {
      tr.pending.back() = tr.light;
    } else {
      handed_over.push_back(k);
    }
  }
  std::lock_guard lk(mu_);
  for (std::size_t k : handed_over) {
    const Track& tr = tracks_[k];
    histories_[k].replace_last(tr.light);
    std::vector<LightSample>& rows = streams_[k];
    if (!rows.empty() && rows.back().c[LightSample::t] == tr.last_t) rows.back() = tr.light;
  }
  log_.push_back(logged);
}

const std::vector<LightSample>& SessionRecorder::stream_rows(std::size_t k) const {
  // Without a comparison the stream rows are the run's history records, row for row: one vector
  // serves both (a second would copy every record once more on the hot path).
  return tracks_.size() == 1 ? tracks_[k].pending : pending_stream_[k];
}

void SessionRecorder::flush() {
  const bool any = std::any_of(tracks_.begin(), tracks_.end(), [](const Track& tr) { return !tr.pending.empty(); }) ||
                   !stream_rows(0).empty();
  if (!any) return;
  std::lock_guard lk(mu_);
  // The streams stay row for row: they are cleared and filled together.
  const bool untaken = streams_.front().size() + stream_rows(0).size() > kStreamCap;  // nobody is taking them
  for (std::size_t k = 0; k < tracks_.size(); ++k) {
    if (untaken) streams_[k].clear();
    streams_[k].insert(streams_[k].end(), stream_rows(k).begin(), stream_rows(k).end());
    pending_stream_[k].clear();
  }
  for (std::size_t k = 0; k < tracks_.size(); ++k) {
    for (const LightSample& row : tracks_[k].pending) histories_[k].append(row);
    tracks_[k].pending.clear();
  }
}

std::shared_ptr<const SessionInfo> SessionRecorder::session() const {
  std::lock_guard lk(mu_);
  return info_;
}

HistoryColumns SessionRecorder::query(std::size_t run, double t0, double t1, std::size_t max_points) const {
  HistoryColumns h = histories_[run].query(t0, t1, max_points);
  h.xi = xi_size(info_->run_scenario(run).controller);
  return h;
}

HistoryColumns SessionRecorder::history(std::size_t run, double t0, double t1, std::size_t max_points) const {
  std::lock_guard lk(mu_);
  if (run >= histories_.size()) return {};
  return query(run, t0, t1, max_points);
}

RunHistoryRead SessionRecorder::history(const std::optional<std::string_view>& name, double t0, double t1,
                                        std::size_t max_points) const {
  std::lock_guard lk(mu_);
  RunHistoryRead r{info_, name ? info_->find(*name) : std::optional<std::size_t>(0), {}};
  if (r.run) r.columns = query(*r.run, t0, t1, max_points);
  return r;
}

SessionHistories SessionRecorder::histories(double t0, double t1, std::size_t max_points) const {
  std::lock_guard lk(mu_);
  SessionHistories out{info_, {}};
  out.runs.reserve(histories_.size());
  for (std::size_t k = 0; k < histories_.size(); ++k) out.runs.push_back({info_->name(k), query(k, t0, t1, max_points)});
  return out;
}

StreamBatch SessionRecorder::take_stream(std::size_t max_samples) {
  StreamBatch b;
  std::vector<std::size_t> rows;
  std::lock_guard lk(mu_);
  b.seq = ++stream_seq_;
  b.session = info_;
  b.xi = xi_size(info_->run_scenario(0).controller);
  // Thinned here, under the lock, so that the streams keep their capacity: handing the buffers
  // out would make the stepping thread allocate (and page-fault) megabytes per batch at max speed.
  peak_rows(streams_, max_samples, rows);
  auto pick = [&rows](const std::vector<LightSample>& in, std::vector<LightSample>& out) {
    out.reserve(rows.size());
    for (std::size_t i : rows) out.push_back(in[i]);
  };
  pick(streams_.front(), b.samples);
  if (info_->compared()) b.primary = info_->name(0);
  for (std::size_t k = 1; k < streams_.size(); ++k) {
    b.run_names.push_back(info_->name(k));
    pick(streams_[k], b.runs.emplace_back());
  }
  b.skipped = streams_.front().size() - b.samples.size();
  for (std::vector<LightSample>& st : streams_) st.clear();
  return b;
}

RecordedSession SessionRecorder::recorded_session() const {
  std::lock_guard lk(mu_);
  double t = 0.0;
  for (const HistoryStore& h : histories_)
    if (const double last = h.last_time(); !std::isnan(last)) t = std::max(t, last);
  return record_session(info_, log_, t);
}

RecordedSession SessionRecorder::loaded_session() const {
  std::lock_guard lk(mu_);
  return {info_->scenario, 0.0, info_->compare, info_};
}

std::size_t SessionRecorder::memory_bytes() const {
  std::lock_guard lk(mu_);
  std::size_t bytes = 0;
  for (const HistoryStore& h : histories_) bytes += h.memory_bytes();
  return bytes;
}

}  // namespace hstsim::runtime
