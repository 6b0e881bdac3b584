// Today's exact bytes of GET /api/state's body (state_to_json as json_response dumps it) for a
// single run built by hand (session_fixture.hpp), so that a field renamed, added or dropped, or
// a value written another way, fails here and is made on purpose. SessionShape.* holds a
// comparison's state to the same shape run by run.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "server/codec/api_codec.hpp"
#include "tests/codec/session_fixture.hpp"

namespace hstsim::codec {
namespace {

namespace ts = testing_session;

/// A snapshot of `names` with a sample and a status that are not the defaults'.
std::string state_bytes(const std::vector<std::string>& names) {
  runtime::Snapshot s = ts::snapshot(ts::session(names, 7));
  s.sample.p.t = 12.5;
  s.sample.p.x = 1234.5678901234;
  s.sample.p.v = 49.999;
  s.sample.p.e = -0.00125;
  s.sample.p.F = 2.5e5;
  s.speed = 4;
  s.running = true;
  return state_to_json(s).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);  // as json_response
}

TEST(StateBytes, ASingleRunsStateIsTodaysBytes) {
  EXPECT_EQ(state_bytes({""}),
      "{\"duration\":0.0,\"epoch\":7,\"estimates\":{\"D\":0.0,\"a\":0.0,\"b\":0.0,\"c\":0.0,"
      "\"healthy_est\":0.0,\"lambda\":0.0,\"rho\":0.0,\"rho_true\":0.0,\"vartheta\":0.0,\"xi\":[],"
      "\"xi_true\":[]},\"faults\":[],\"gains\":{\"delta0\":0.0,\"eps\":0.001,\"gamma_D\":62500.0,"
      "\"gamma_a\":1.0,\"gamma_b\":0.00015625,\"gamma_c\":2.441e-08,\"gamma_lambda\":0.002,"
      "\"gamma_rho\":0.0,\"gamma_rho_knu\":0.0,\"gamma_theta\":0.01039,\"gamma_xi\":0.0,"
      "\"k1\":0.0015625,\"k2\":1.2207e-06,\"kd\":800000.0,\"ki\":40000.0,\"kp\":400000.0,\"r1\":1.0,"
      "\"r2\":2.0,\"sigma\":0.0,\"switching\":\"sign\"},\"line\":null,\"modes\":[],\"motors\":0,"
      "\"output_every\":0.1,\"realtime_factor\":0.0,\"running\":true,"
      "\"runs\":[{\"controller\":\"adaptive\",\"metrics\":{\"braking_energy_kwh\":0.0,"
      "\"chattering_hz\":0.0,\"distance_km\":0.0,\"energy_drawn_kwh\":0.0,\"energy_net_kwh\":0.0,"
      "\"energy_net_kwh_per_km\":0.0,\"energy_returned_kwh\":0.0,\"final_abs_e\":0.0,"
      "\"jerk_above_comfort_s\":0.0,\"max_abs_F\":0.0,\"max_abs_e\":0.0,\"max_abs_e_after_100s\":0.0,"
      "\"max_abs_ev\":0.0,\"max_abs_jerk\":0.0,\"rms_e\":0.0,\"rms_jerk\":0.0,\"saturated_s\":0.0,"
      "\"saturated_s_per_motor\":[],\"sim_time\":0.0,\"stations\":[],\"stations_missed\":0,\"steps\":0,"
      "\"traction_energy_kwh\":0.0,\"worst_delay_s\":null,\"worst_stop_error_m\":null},\"name\":\"\","
      "\"sample\":{\"F\":0.0,\"V2\":null,\"e\":0.0,\"ev\":0.0,\"nu0\":0.0,\"t\":0.0,\"v\":0.0,"
      "\"x\":0.0},\"status\":\"ok\",\"steps\":100}],\"sample\":{\"F\":250000.0,\"V2\":null,\"am\":0.0,"
      "\"dbar\":0.0,\"e\":-0.00125,\"ev\":0.0,\"healthy\":0.0,\"mode\":1,\"motor_force\":[],"
      "\"nu0\":0.0,\"t\":12.5,\"v\":49.999,\"vm\":0.0,\"x\":1234.5678901234,\"xm\":0.0,\"z2\":0.0},"
      "\"scenario\":\"wire\",\"speed\":4.0,\"status\":\"ok\",\"steps\":0,\"t\":12.5}");
}

}  // namespace
}  // namespace hstsim::codec
