// The live server's snapshots, called directly on a runner: the columns come from its history
// with the faults the session injected, the render thread answers with a PNG of the requested
// size, its queue is bounded, and without a back end every render fails with the reason.

#include "server/snapshot/render_service.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <future>
#include <optional>
#include <string>

#include "paper_cases.hpp"
#include "png_image.hpp"
#include "server/render/theme_style.hpp"

namespace hstsim::snapshot {
namespace {

using namespace std::chrono_literals;

runtime::CommandResult call(runtime::SimRunner& r, runtime::RunnerCommand c) {
  std::promise<runtime::CommandResult> p;
  auto f = p.get_future();
  EXPECT_TRUE(r.submit(std::move(c), [&](const runtime::CommandResult& res) { p.set_value(res); }));
  EXPECT_EQ(f.wait_for(10s), std::future_status::ready);
  return f.get();
}

struct Rendered {
  std::vector<std::uint8_t> png;
  std::string error;
};

Rendered render_and_wait(http::SnapshotService& s, const http::SnapshotService::Request& req) {
  std::promise<Rendered> p;
  auto f = p.get_future();
  EXPECT_TRUE(s.render(req, [&](std::vector<std::uint8_t> png, std::string error) { p.set_value({std::move(png), std::move(error)}); }));
  EXPECT_EQ(f.wait_for(60s), std::future_status::ready);
  return f.get();
}

TEST(HistoryTrack, AreTheLiveHistoryWithTheInjectedFaults) {
  runtime::SimRunner runner(fixtures::paper_case(1));
  call(runner, runtime::Control{runtime::Control::Action::step, 2000});
  FaultSpec f;
  f.motor = 5;
  f.from = runtime::kNow;
  f.force = constant_signal(1e5);
  ASSERT_TRUE(call(runner, Command{InjectFault{f}}).ok);
  call(runner, runtime::Control{runtime::Control::Action::step, 1000});
  double from = 0.0, to = 0.0;  // the whole run
  const render::SessionTrack s = history_track(runner, from, to, 640);
  EXPECT_EQ(from, 0.0);
  EXPECT_DOUBLE_EQ(to, 3.0);
  ASSERT_EQ(s.runs.size(), 1u);
  const render::RunTrack& c = s.runs[0];
  EXPECT_EQ(c.name, "");
  const runtime::HistoryColumns h = runner.history(0.0, 3.0, 1u << 20);
  EXPECT_EQ(c.t, h.c[LightSample::t]);
  EXPECT_EQ(c.e, h.c[LightSample::e]);
  EXPECT_EQ(c.healthy_true, h.c[LightSample::healthy]);
  EXPECT_EQ(c.healthy_true.back(), 15.0);
  const bool injected = std::any_of(s.intervals.begin(), s.intervals.end(), [](const render::Interval& i) {
    return i.kind == render::Interval::Kind::fault && i.t0 == 2.0 && i.label.find("motor 5") != std::string::npos;
  });
  EXPECT_TRUE(injected);
  EXPECT_EQ(s.title, "paper-case1");
}

TEST(HistoryTrack, ARunThatHasNotMovedStillGetsAWindow) {
  runtime::SimRunner runner(fixtures::paper_case(1));
  double from = 0.0, to = 0.0;
  const render::SessionTrack s = history_track(runner, from, to, 640);
  EXPECT_GT(to, from);
  ASSERT_EQ(s.runs.size(), 1u);
  EXPECT_EQ(s.runs[0].t.size(), 1u);
}

/// Paper case 1 with the adaptive law, the fixed-gain law and the PID side by side, as the
/// server loads a scenario with "compare".
runtime::LoadScenario three_controllers() {
  Scenario base = fixtures::paper_case(1);
  base.duration = 100.0;
  auto with_kind = [&](ControllerKind k) {
    Scenario sc = base;
    sc.controller.kind = k;
    return sc;
  };
  return {base,
          {{"adaptive", base}, {"fixed_gain", with_kind(ControllerKind::fixed_gain)}, {"pid", with_kind(ControllerKind::pid)}}};
}

TEST(HistoryTrack, AComparisonBringsEveryRunsHistory) {
  runtime::SimRunner runner(fixtures::paper_case(1));
  runtime::LoadScenario load = three_controllers();
  load.compare[2].scenario.limits.max_abs_e = 0.1;  // pid: exceeded at once (the initial offset is 0.55 m)
  ASSERT_TRUE(call(runner, load).ok);
  call(runner, runtime::Control{runtime::Control::Action::step, 3000});
  double from = 0.0, to = 0.0;
  const render::SessionTrack s = history_track(runner, from, to, 640);
  EXPECT_DOUBLE_EQ(to, 3.0);
  ASSERT_EQ(s.runs.size(), 3u);
  EXPECT_EQ(s.runs[0].name, "adaptive");
  EXPECT_EQ(s.runs[1].name, "fixed_gain");
  EXPECT_EQ(s.runs[2].name, "pid");
  EXPECT_TRUE(std::isnan(s.runs[0].diverged_at));
  EXPECT_TRUE(std::isnan(s.runs[1].diverged_at));
  for (std::size_t k = 0; k < 3; ++k) {
    const render::RunTrack& r = s.runs[k];
    const runtime::HistoryColumns h = runner.history(k, from, to, 640 * 4);
    EXPECT_EQ(r.t, h.c[LightSample::t]) << r.name;
    EXPECT_EQ(r.x, h.c[LightSample::x]) << r.name;
    EXPECT_EQ(r.e, h.c[LightSample::e]) << r.name;
    EXPECT_EQ(r.ev, h.c[LightSample::ev]) << r.name;
    EXPECT_EQ(r.F, h.c[LightSample::F]) << r.name;
    EXPECT_EQ(r.healthy_true, h.c[LightSample::healthy]) << r.name;
    ASSERT_FALSE(r.e.empty()) << r.name;
  }
  EXPECT_NE(s.runs[1].e.back(), s.runs[0].e.back()) << "fixed_gain is not the adaptive run";
  const auto snap = runner.latest();
  ASSERT_EQ(snap->runs.size(), 3u);
  ASSERT_EQ(snap->runs[2].status.state, RunState::diverged);
  EXPECT_EQ(s.runs[2].diverged_at, snap->runs[2].status.t);
  const render::Figure f = render::build_track_figure(s, {render::TrackPanel::error}, from, to);
  ASSERT_EQ(f.legend.size(), 3u);
  EXPECT_EQ(f.legend[2].label.rfind("pid (diverged at ", 0), 0u) << f.legend[2].label;

  // Loaded again without compare: one run, unnamed.
  ASSERT_TRUE(call(runner, runtime::LoadScenario{fixtures::paper_case(1), {}}).ok);
  call(runner, runtime::Control{runtime::Control::Action::step, 100});
  from = to = 0.0;
  const render::SessionTrack single = history_track(runner, from, to, 640);
  ASSERT_EQ(single.runs.size(), 1u);
  EXPECT_EQ(single.runs[0].name, "");
}

/// Pixels of exactly the palette's third and fourth colours: a comparison's second and third runs.
std::pair<int, int> compared_run_pixels(const render::test::Image& img) {
  const render::ThemeStyle& st = render::theme_style(render::Theme::light);
  int second = 0, third = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      second += img.at(x, y) == st.palette[static_cast<std::size_t>(render::compared_run_color(1))];
      third += img.at(x, y) == st.palette[static_cast<std::size_t>(render::compared_run_color(2))];
    }
  return {second, third};
}

TEST(RenderService, TheLiveSnapshotOfAComparisonDrawsEveryRun) {
  runtime::SimRunner runner(fixtures::paper_case(1));
  call(runner, runtime::Control{runtime::Control::Action::step, 20000});
  const auto service = make_render_service(runner);
  http::SnapshotService::Request req;
  req.look.render.width = 800;
  req.look.render.height = 450;
  req.look.panels = {render::TrackPanel::error, render::TrackPanel::speed_error, render::TrackPanel::force};
  Rendered r = render_and_wait(*service, req);
  ASSERT_EQ(r.error, "");
  const auto [second0, third0] = compared_run_pixels(render::test::decode_png(r.png));
  EXPECT_EQ(second0 + third0, 0) << "one run: no compared run's colour";

  ASSERT_TRUE(call(runner, three_controllers()).ok);
  call(runner, runtime::Control{runtime::Control::Action::step, 20000});
  r = render_and_wait(*service, req);
  ASSERT_EQ(r.error, "");
  const auto [second, third] = compared_run_pixels(render::test::decode_png(r.png));
  EXPECT_GT(second, 100) << "fixed_gain's curves and legend swatch";
  EXPECT_GT(third, 100) << "pid's curves and legend swatch";
}

TEST(RenderService, RendersTheLiveRunToAPngOfTheRequestedSize) {
  runtime::SimRunner runner(fixtures::paper_case(2));
  call(runner, runtime::Control{runtime::Control::Action::step, 5000});
  const auto service = make_render_service(runner);
  http::SnapshotService::Request req;
  req.look.render.width = 400;
  req.look.render.height = 260;
  req.look.panels = {render::TrackPanel::error, render::TrackPanel::healthy};
  req.look.render.theme = render::Theme::print;
  const Rendered r = render_and_wait(*service, req);
  ASSERT_EQ(r.error, "");
  const render::test::Image img = render::test::decode_png(r.png);
  EXPECT_EQ(img.width, 400);
  EXPECT_EQ(img.height, 260);
  EXPECT_NE(service->backend(), "none");
}

TEST(RenderService, ARequestDrawsTheRunItHoldsAndWithoutOneNothing) {
  // One render service for every session of a server: each request names its session's runner.
  auto run = std::make_shared<runtime::SimRunner>(fixtures::paper_case(2));
  call(*run, runtime::Control{runtime::Control::Action::step, 5000});
  const auto service = make_render_service();
  http::SnapshotService::Request req;
  req.look.render.width = 400;
  req.look.render.height = 260;
  const Rendered none = render_and_wait(*service, req);
  EXPECT_TRUE(none.png.empty());
  EXPECT_NE(none.error.find("no run"), std::string::npos) << none.error;
  req.runner = run;
  const Rendered r = render_and_wait(*service, req);
  ASSERT_EQ(r.error, "");
  const render::test::Image img = render::test::decode_png(r.png);
  EXPECT_EQ(img.width, 400);
  run->stop();
}

TEST(RenderService, TheQueueIsBoundedAndEveryAcceptedRenderIsAnswered) {
  runtime::SimRunner runner(fixtures::paper_case(2));
  call(runner, runtime::Control{runtime::Control::Action::step, 20000});
  const auto service = make_render_service(runner);
  std::atomic<int> answered{0};
  int accepted = 0, refused = 0;
  http::SnapshotService::Request req;
  req.look.render.width = 1280;
  req.look.render.height = 720;
  // Fifty requests in a burst: the render thread draws one in milliseconds, the burst takes
  // microseconds, so all but the few it can hold are refused.
  for (int i = 0; i < 50; ++i) {
    if (service->render(req, [&](std::vector<std::uint8_t>, std::string) { ++answered; }))
      ++accepted;
    else
      ++refused;
  }
  EXPECT_GT(refused, 0);
  EXPECT_LE(accepted, 5) << "four queued and at most one being drawn";
  const auto end = std::chrono::steady_clock::now() + 60s;
  while (answered < accepted && std::chrono::steady_clock::now() < end) std::this_thread::sleep_for(5ms);
  EXPECT_EQ(answered, accepted);
}

TEST(RenderService, WithoutABackEndEveryRenderFailsWithTheReason) {
  // No font: no renderer. Restored afterwards, for the tests after it when the binary runs as
  // one process.
  const char* before = std::getenv("HSTSIM_FONT_DIR");
  const std::optional<std::string> saved = before ? std::optional<std::string>(before) : std::nullopt;
  ::setenv("HSTSIM_FONT_DIR", "/nonexistent", 1);
  {
    runtime::SimRunner runner(fixtures::paper_case(1));
    const auto service = make_render_service(runner);
    const Rendered r = render_and_wait(*service, {});
    EXPECT_TRUE(r.png.empty());
    EXPECT_NE(r.error.find("DejaVuSans.ttf"), std::string::npos) << r.error;
    EXPECT_EQ(service->backend(), "none");
  }
  if (saved) ::setenv("HSTSIM_FONT_DIR", saved->c_str(), 1);
  else ::unsetenv("HSTSIM_FONT_DIR");
}

}  // namespace
}  // namespace hstsim::snapshot
