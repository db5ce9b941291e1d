// Target lists (core/flyby/target_list.h): the 23-city file and strict errors.

#include "core/flyby/target_list.h"

#include <gtest/gtest.h>

#include <fstream>
#include <numbers>
#include <sstream>

#include "core/error.h"
#include "tests/support/test_data.h"

namespace ogns {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(TargetList, Cities23HoldsTheThesisTargetsAndTwentyMoreOnBothHemispheres) {
  const std::string path = test::testData("targets/cities23.csv");
  const std::vector<Target> t = parseTargetList(readFile(path), path);
  ASSERT_EQ(t.size(), 23u);
  EXPECT_EQ(t[0].name, "Halifax");
  EXPECT_NEAR(t[0].site.latDeg(), 44.6488, 1e-12);
  EXPECT_NEAR(t[0].site.lonDeg(), -63.5752, 1e-12);
  EXPECT_EQ(t[1].name, "Rio de Janeiro");
  EXPECT_NEAR(t[1].site.latDeg(), -22.9068, 1e-12);
  EXPECT_NEAR(t[1].site.lonDeg(), -43.1729, 1e-12);
  EXPECT_EQ(t[2].name, "Mumbai");
  EXPECT_NEAR(t[2].site.latDeg(), 19.0760, 1e-12);
  EXPECT_NEAR(t[2].site.lonDeg(), 72.8777, 1e-12);
  int north = 0, south = 0, east = 0, west = 0;
  for (const Target& x : t) {
    (x.site.latDeg() >= 0 ? north : south)++;
    (x.site.lonDeg() >= 0 ? east : west)++;
    EXPECT_EQ(x.min_elevation_rad, 0.0);
    EXPECT_FALSE(x.min_sun_elevation_rad.has_value());
  }
  EXPECT_GE(north, 8);
  EXPECT_GE(south, 8);
  EXPECT_GE(east, 8);
  EXPECT_GE(west, 8);
}

TEST(TargetList, OptionalColumnsDefaultMaskAndRoundTrip) {
  const std::string text =
      "# comment\n\n"
      "A,10,200\n"          // longitude > 180: 160 W
      "B,-5.5,20,120,30\n"  // own mask
      "C,1,2,,,-6\n";       // default mask, Sun condition
  const std::vector<Target> t = parseTargetList(text, "mem", 5 * kDeg);
  ASSERT_EQ(t.size(), 3u);
  EXPECT_NEAR(t[0].site.lonDeg(), -160.0, 1e-12);
  EXPECT_NEAR(t[0].min_elevation_rad, 5 * kDeg, 1e-15);
  EXPECT_NEAR(t[1].site.height_m, 120.0, 1e-12);
  EXPECT_NEAR(t[1].min_elevation_rad, 30 * kDeg, 1e-15);
  ASSERT_TRUE(t[2].min_sun_elevation_rad.has_value());
  EXPECT_NEAR(*t[2].min_sun_elevation_rad, -6 * kDeg, 1e-15);
  const std::vector<Target> back = parseTargetList(formatTargetList(t), "again");
  ASSERT_EQ(back.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(back[i].name, t[i].name);
    EXPECT_NEAR(back[i].site.lat_rad, t[i].site.lat_rad, 1e-15);
    EXPECT_NEAR(back[i].site.lon_rad, t[i].site.lon_rad, 1e-15);
    EXPECT_NEAR(back[i].min_elevation_rad, t[i].min_elevation_rad, 1e-15);
  }
}

struct Bad {
  const char* text;
  int line, column;
  const char* field;
};

TEST(TargetList, MalformedLinesNameLineColumnAndField) {
  const Bad cases[] = {
      {"name,lat_deg,lon_deg\nA,95,0\n", 2, 3, "lat_deg"},
      {"A,1,2\nB,x,2\n", 2, 3, "lat_deg"},
      {"A,1,2\nA,3,4\n", 2, 1, "name"},
      {"A,1\n", 1, 1, "columns"},
      {"A,1,2,0,91\n", 1, 9, "min_elevation_deg"},
      {"A,1,2 ,0, 10,abc\n", 1, 14, "min_sun_elevation_deg"},
      {",1,2\n", 1, 1, "name"},
      {"A,1,2,3,4,5,6\n", 1, 1, "columns"},
      {"A,1.5e,2\n", 1, 3, "lat_deg"},
      {"# only a comment\n", 0, 0, "targets"},
  };
  for (const Bad& b : cases) {
    try {
      parseTargetList(b.text, "list.csv");
      ADD_FAILURE() << "accepted: " << b.text;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kParse) << b.text;
      EXPECT_EQ(e.context().file, "list.csv");
      EXPECT_EQ(e.context().line, b.line) << b.text;
      EXPECT_EQ(e.context().column, b.column) << b.text;
      EXPECT_EQ(e.context().field, b.field) << b.text;
    }
  }
}

}  // namespace
}  // namespace ogns
