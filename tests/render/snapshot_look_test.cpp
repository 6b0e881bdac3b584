// The look of a snapshot read from text (read_snapshot_look): the one set of rules `hstsim
// snapshot` and GET /api/snapshot.png apply, every refusal naming its field.

#include <gtest/gtest.h>

#include "server/render/snapshot_look.hpp"

namespace hstsim::render {
namespace {

TEST(SnapshotLook, NothingGivenIsTheDefaultLook) {
  std::vector<Error> errors;
  const SnapshotLook look = read_snapshot_look({}, errors);
  EXPECT_TRUE(errors.empty());
  EXPECT_EQ(look.render.width, 1280);
  EXPECT_EQ(look.render.height, 720);
  EXPECT_EQ(look.render.theme, Theme::light);
  EXPECT_EQ(look.panels, (std::vector<TrackPanel>{TrackPanel::distance, TrackPanel::error}));
}

TEST(SnapshotLook, GivenValuesAreTaken) {
  std::vector<Error> errors;
  const SnapshotLook look = read_snapshot_look({"64", "4096", "print", "force,healthy"}, errors);
  EXPECT_TRUE(errors.empty());
  EXPECT_EQ(look.render.width, 64);
  EXPECT_EQ(look.render.height, 4096);
  EXPECT_EQ(look.render.theme, Theme::print);
  EXPECT_EQ(look.panels, (std::vector<TrackPanel>{TrackPanel::force, TrackPanel::healthy}));
}

TEST(SnapshotLook, EveryBadValueIsRefusedAtOnceNamingItsField) {
  std::vector<Error> errors;
  const SnapshotLook look = read_snapshot_look({"63", "12.5", "dark", "distance,torque"}, errors);
  ASSERT_EQ(errors.size(), 4u);
  EXPECT_EQ(errors[0].path, "width");
  EXPECT_EQ(errors[0].message, "must be a whole number of pixels within 64..4096 (got \"63\")");
  EXPECT_EQ(errors[1].path, "height");
  EXPECT_EQ(errors[2].path, "theme");
  EXPECT_EQ(errors[2].message, "must be light or print (got \"dark\")");
  EXPECT_EQ(errors[3].path, "panels");
  EXPECT_NE(errors[3].message.find("torque"), std::string::npos) << errors[3].message;
  EXPECT_EQ(look.render.width, 1280) << "a refused value leaves the default";
  for (const char* bad : {"4097", "", " 640", "640px", "1e3", "-64"}) {
    errors.clear();
    read_snapshot_look({bad, std::nullopt, std::nullopt, std::nullopt}, errors);
    EXPECT_EQ(errors.size(), 1u) << '"' << bad << '"';
  }
  errors.clear();
  read_snapshot_look({std::nullopt, std::nullopt, std::nullopt, "error,error"}, errors);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].message.find("listed twice"), std::string::npos) << errors[0].message;
}

}  // namespace
}  // namespace hstsim::render
