// Today's exact bytes of a history's description in both /ws encodings: the JSON message and the
// header of a compact frame. Each writes the run's {name, envelope, resolution, points} its own
// way (the JSON by hand with the shortest round-trip number, so a whole resolution is "30"; the
// frame through the JSON library, "30.0"); both come from one field list (history_fields.hpp),
// and a change to either encoding's bytes fails here.

#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "server/codec/api_codec.hpp"
#include "server/codec/columns_frame.hpp"

namespace hstsim::codec {
namespace {

/// Two runs: an overview (envelope) at a fractional resolution and raw samples at a whole one.
runtime::SessionHistories two_runs() {
  auto info = std::make_shared<runtime::SessionInfo>();
  info->epoch = 12;
  runtime::SessionHistories h{info, {}};
  const double resolutions[2] = {0.25, 30.0};
  for (std::size_t k = 0; k < 2; ++k) {
    runtime::RunHistory& r = h.runs.emplace_back();
    r.name = k == 0 ? "adaptive \"a\"" : "pid";
    r.columns.envelope = k == 0;
    r.columns.resolution = resolutions[k];
    for (int c = 0; c < LightSample::channels(0); ++c)
      for (std::size_t i = 0; i < 2 - k; ++i)
        r.columns.c[c].push_back(c == LightSample::t ? 0.5 * static_cast<double>(i) : 1.0 / 3.0 + c + static_cast<double>(i));
  }
  return h;
}

TEST(HistoryBytes, TheJsonMessageIsTodaysBytes) {
  EXPECT_EQ(history_message(two_runs()),
            "{\"type\":\"history\",\"epoch\":12,\"runs\":["
            "{\"name\":\"adaptive \\\"a\\\"\",\"envelope\":true,\"resolution\":0.25,\"points\":2,"
            "\"t\":[0,0.5],\"x\":[1.333333,2.333333],\"v\":[2.333333,3.333333],\"xm\":[3.333333,4.333333],"
            "\"vm\":[4.333333,5.333333],"
            "\"e\":[5.333333,6.333333],\"ev\":[6.333333,7.333333],\"F\":[7.333333,8.333333],"
            "\"nu0\":[8.333333,9.333333],\"z2\":[9.333333,10.33333],"
            "\"am\":[10.33333,11.33333],\"mode\":[11.33333,12.33333],\"healthy\":[12.33333,13.33333],"
            "\"healthy_est\":[13.33333,14.33333],\"rho_h\":[14.33333,15.33333],"
            "\"rho_true\":[15.33333,16.33333],\"lambda\":[16.33333,17.33333],\"V2\":[17.33333,18.33333],"
            "\"dbar\":[18.33333,19.33333]"
            "},{\"name\":\"pid\",\"envelope\":false,\"resolution\":30,\"points\":1,"
            "\"t\":[0],\"x\":[1.333333],\"v\":[2.333333],\"xm\":[3.333333],\"vm\":[4.333333],\"e\":[5.333333],"
            "\"ev\":[6.333333],\"F\":[7.333333],"
            "\"nu0\":[8.333333],\"z2\":[9.333333],\"am\":[10.33333],\"mode\":[11.33333],"
            "\"healthy\":[12.33333],\"healthy_est\":[13.33333],\"rho_h\":[14.33333],\"rho_true\":[15.33333],"
            "\"lambda\":[16.33333],\"V2\":[17.33333],\"dbar\":[18.33333]"
            "}]}");
}

TEST(HistoryBytes, AFramesHeaderIsTodaysBytes) {
  const auto parts = history_parts(two_runs(), 256);
  ASSERT_EQ(parts.size(), 2u);
  const std::string runs =
      "\"runs\":[{\"name\":\"adaptive \\\"a\\\"\",\"envelope\":true,\"resolution\":0.25,\"points\":2},"
      "{\"name\":\"pid\",\"envelope\":false,\"resolution\":30.0,\"points\":1}]";
  const std::string want[2] = {
      "{\"type\":\"history\",\"epoch\":12," + runs + ",\"part\":0,\"parts\":2,\"points\":2,\"columns\":["
          "\"0.t:f64\",\"0.x:f64\",\"0.xm:f64\",\"0.v:f32\",\"0.vm:f32\",\"0.e:f32\","
          "\"0.ev:f32\",\"0.F:f32\",\"0.nu0:f32\",\"0.z2:f32\",\"0.am:f32\",\"0.mode:f32\","
          "\"0.healthy:f32\",\"0.healthy_est:f32\",\"0.rho_h:f32\",\"0.rho_true:f32\",\"0.lambda:f32\",\"0.V2:f32\","
          "\"0.dbar:f32\"]}",
      "{\"type\":\"history\",\"epoch\":12," + runs + ",\"part\":1,\"parts\":2,\"points\":1,\"columns\":["
          "\"1.t:f64\",\"1.x:f64\",\"1.xm:f64\",\"1.v:f32\",\"1.vm:f32\",\"1.e:f32\","
          "\"1.ev:f32\",\"1.F:f32\",\"1.nu0:f32\",\"1.z2:f32\",\"1.am:f32\",\"1.mode:f32\","
          "\"1.healthy:f32\",\"1.healthy_est:f32\",\"1.rho_h:f32\",\"1.rho_true:f32\",\"1.lambda:f32\",\"1.V2:f32\","
          "\"1.dbar:f32\"]}"};
  for (std::size_t p = 0; p < 2; ++p) {
    const std::string& frame = *parts[p];
    ASSERT_GE(frame.size(), 8u);
    std::uint32_t length = 0;
    std::memcpy(&length, frame.data() + 4, 4);
    ASSERT_LE(8u + length, frame.size());
    std::string padded = want[p];
    padded.append((8 - padded.size() % 8) % 8, ' ');
    EXPECT_EQ(frame.substr(8, length), padded) << "part " << p;
  }
}

}  // namespace
}  // namespace hstsim::codec
