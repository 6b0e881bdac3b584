#include "server/snapshot/render_service.hpp"

#include "engine/core/trace_shape.hpp"

#include <algorithm>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "engine/runtime/thread_name.hpp"
#include "server/render/renderer.hpp"

namespace hstsim::snapshot {

render::SessionTrack history_track(const runtime::SimRunner& runner, double& from, double& to, int width_px) {
  const auto snap = runner.latest();
  const double now = snap->t;
  if (!(to > from)) {
    from = 0.0;
    to = now;
  }
  to = std::max(to, from + 1e-3);  // a run that has not moved yet still gets axes
  // Two points per pixel column are all the renderer keeps; the history's envelope pairs
  // preserve the peaks.
  // Every run's in one read, so that the runs drawn together are of one session.
  const runtime::SessionHistories read = runner.histories(from, to, static_cast<std::size_t>(width_px) * 4);
  // A run's status from the snapshot taken before the read: a run it does not name (a scenario
  // loaded in between) is drawn without a divergence mark.
  auto diverged_at = [&snap](const std::string& name) {
    for (const runtime::RunView& r : snap->runs)
      if (r.name == name && r.status.state == RunState::diverged) return r.status.t;
    return std::numeric_limits<double>::quiet_NaN();
  };
  render::SessionTrack track;
  using L = LightSample;
  for (std::size_t k = 0; k < read.runs.size(); ++k) {
    const runtime::RunHistory& run = read.runs[k];
    const runtime::HistoryColumns& h = run.columns;
    render::RunTrack& r = track.runs.emplace_back();
    r.name = run.name;
    r.diverged_at = diverged_at(run.name);
    r.t = h.c[L::t];
    r.x = h.c[L::x];
    r.xm = h.c[L::xm];
    r.e = h.c[L::e];
    r.ev = h.c[L::ev];
    r.F = h.c[L::F];
    r.nu0 = h.c[L::nu0];
    r.healthy_true = h.c[L::healthy];
    r.healthy_est = h.c[L::healthy_est];
    const std::vector<std::string> names = trace_shape(read.session->run_scenario(k).controller).diagnostics;
    for (std::size_t i = 0; i < names.size(); ++i) r.diagnostics.push_back({names[i], h.c[L::diag0 + static_cast<int>(i)]});
  }
  // The modes and the line of the load the histories are of, and every fault the live run has
  // (injected ones too).
  const Scenario& sc = read.session->scenario;
  std::vector<FaultSpec> faults;
  for (const runtime::FaultView& f : snap->faults)
    if (!f.cancelled) faults.push_back(f.spec);
  const render::RunTrack& first = track.runs.front();
  track.intervals = render::scenario_intervals(sc, faults, std::max(to, now), first.t, first.x);
  if (sc.line) track.profile = render::line_profile(*sc.line);
  track.title = snap->scenario + (snap->status.state == RunState::diverged ? " (diverged)" : "");
  return track;
}

namespace {

/// The render thread: it creates the GL context, owns it for the server's life (contexts are
/// bound to their thread, and Mesa leaks per context created) and works through a short queue.
class RenderThreadService : public http::SnapshotService {
 public:
  static constexpr std::size_t kQueue = 4;

  /// Starts the render thread, which creates the context without holding up the server's start.
  explicit RenderThreadService(const runtime::SimRunner* runner) : runner_(runner) {
    thread_ = std::thread([this] {
      runtime::name_this_thread("hstsim-render");
      std::string backend, failure;
      try {
        renderer_ = render::make_renderer();
        backend = renderer_->backend();
      } catch (const std::exception& e) {
        failure = e.what();
        std::fprintf(stderr, "hstsim serve: no snapshot renderer (%s); /api/snapshot.png answers 500\n", e.what());
      }
      {
        std::lock_guard lk(mu_);
        backend_ = backend.empty() ? "none" : backend;
        failure_ = failure;
      }
      loop();
    });
  }

  ~RenderThreadService() override {
    {
      std::lock_guard lk(mu_);
      stop_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }

  std::string backend() const override {
    std::lock_guard lk(mu_);
    return backend_;
  }

  bool render(const Request& request, Done done) override {
    {
      std::lock_guard lk(mu_);
      if (stop_ || queue_.size() >= kQueue) return false;
      queue_.push_back({request, std::move(done)});
    }
    cv_.notify_one();
    return true;
  }

 private:
  struct Job {
    Request request;
    Done done;
  };

  void loop() {
    for (;;) {
      Job job;
      {
        std::unique_lock lk(mu_);
        cv_.wait(lk, [&] { return stop_ || !queue_.empty(); });
        if (stop_) return;
        job = std::move(queue_.front());
        queue_.pop_front();
      }
      if (!renderer_) {
        job.done({}, "no OpenGL back end works here: " + failure_);
        continue;
      }
      try {
        job.done(draw(job.request), "");
      } catch (const std::exception& e) {  // RenderError, or a figure the renderer refused
        job.done({}, e.what());
      }
    }
  }

  std::vector<std::uint8_t> draw(const Request& r) {
    double from = r.from, to = r.to;
    const runtime::SimRunner* runner = r.runner ? r.runner.get() : runner_;
    if (!runner) throw std::invalid_argument("the render request names no run to draw");
    const render::SessionTrack track = history_track(*runner, from, to, r.look.render.width);
    const render::Figure fig = render::build_track_figure(track, r.look.panels, from, to);
    return renderer_->render_png(fig, r.look.render);
  }

  const runtime::SimRunner* const runner_;  // a request's own runner comes first; may be null
  std::unique_ptr<render::Renderer> renderer_;  // render thread only
  mutable std::mutex mu_;
  std::string backend_ = "starting";  // guarded by mu_
  std::string failure_;               // guarded by mu_; read by the render thread after set
  std::condition_variable cv_;
  std::deque<Job> queue_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace

std::unique_ptr<http::SnapshotService> make_render_service(const runtime::SimRunner* runner) {
  return std::make_unique<RenderThreadService>(runner);
}

}  // namespace hstsim::snapshot
