#pragma once
// A real server on 127.0.0.1 (any free port) around a real runner, for the integration tests.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>

#include "engine/runtime/sim_runner.hpp"
#include "server/codec/scenario_request.hpp"
#include "server/http/http_server.hpp"
#include "test_client.hpp"

namespace hstsim::testing_client {

class ServerFixture : public ::testing::Test {
 protected:
  /// Options for SetUp; tests may change them before calling start().
  http::ServerOptions options() const {
    http::ServerOptions o;
    o.bind = "127.0.0.1";
    o.port = 0;
    o.web_root = web_root_.string();
    o.shutdown_grace_ms = 20;
    return o;
  }

  void SetUp() override {
    namespace fs = std::filesystem;
    base_ = fs::temp_directory_path() / ("hstsim_server_test_" + std::to_string(::getpid()));
    fs::remove_all(base_);
    web_root_ = base_ / "web";
    fs::create_directories(web_root_ / "js");
    std::ofstream(web_root_ / "index.html") << "<!doctype html><title>hstsim</title>";
    std::ofstream(web_root_ / "js" / "app.js") << "console.log('hi');";
    std::ofstream(base_ / "secret.txt") << "outside the web root";
    fs::create_symlink(base_ / "secret.txt", web_root_ / "escape.txt");
    fs::create_directory_symlink(base_, web_root_ / "up");
  }

  void start(http::ServerOptions o, http::SnapshotService* snapshots = nullptr, std::string preset = "paper-case2",
             runtime::RunnerOptions runner_options = {}) {
    runner_ = std::make_unique<runtime::SimRunner>(codec::load_scenario(preset), runner_options);
    server_ = std::make_unique<http::HttpServer>(*runner_, snapshots, std::move(o));
    server_->start();
    port_ = server_->port();
  }
  void start() { start(options()); }

  void TearDown() override {
    if (runner_) runner_->stop();
    server_.reset();
    runner_.reset();
    std::filesystem::remove_all(base_);
  }

  nlohmann::json get_json(const std::string& target) {
    const Reply r = request(port_, "GET", target);
    EXPECT_EQ(r.status, 200) << target << ": " << r.body;
    return nlohmann::json::parse(r.body, nullptr, false);
  }
  Reply post(const std::string& target, const nlohmann::json& body, std::map<std::string, std::string> headers = {}) {
    return request(port_, "POST", target, body.dump(), headers);
  }
  /// What a refused request or message must leave unchanged: the run's time, steps, speed,
  /// scenario, gains, faults and status, the session's commands and the scenario as loaded.
  nlohmann::json fingerprint() {
    nlohmann::json s = get_json("/api/state");
    nlohmann::json f = {{"t", s["t"]},           {"running", s["running"]}, {"speed", s["speed"]},
                        {"scenario", s["scenario"]}, {"gains", s["gains"]},     {"faults", s["faults"]},
                        {"status", s["status"]},  {"steps", s["steps"]}};
    f["schedule"] = get_json("/api/session/scenario")["schedule"];
    f["base"] = get_json("/api/scenario");
    return f;
  }
  /// The value of an unlabelled series in /metrics (-1, and a test failure, if it is missing).
  double metric(const std::string& name) {
    const Reply m = request(port_, "GET", "/metrics");
    const auto pos = m.body.find("\n" + name + " ");
    EXPECT_NE(pos, std::string::npos) << name;
    return pos == std::string::npos ? -1.0 : std::stod(m.body.substr(pos + name.size() + 2));
  }

  std::filesystem::path base_, web_root_;
  std::unique_ptr<runtime::SimRunner> runner_;
  std::unique_ptr<http::HttpServer> server_;
  int port_ = 0;
};

}  // namespace hstsim::testing_client
