// The reprocessing window (`ogns reprocess --since`, POST /v1/reprocessing/run
// "since") and the system clock read as an Instant.
//
// Reference for the leap-second case: IERS Bulletin C 52 — a leap second was
// inserted at the end of 2016-12-31, so the Unix times 1483228799
// (2016-12-31T23:59:59Z) and 1483228800 (2017-01-01T00:00:00Z) are 2 SI
// seconds apart. Adding Unix seconds to 1970-01-01 would make them 1 s apart
// and put every date after 1972 off by the leap seconds.

#include <gtest/gtest.h>

#include <chrono>

#include "api/reprocess_service.h"
#include "api/system_time.h"
#include "core/error.h"

namespace ogns::api {
namespace {

std::chrono::system_clock::time_point unixTime(double s) {
  return std::chrono::system_clock::time_point(
      std::chrono::duration_cast<std::chrono::system_clock::duration>(std::chrono::duration<double>(s)));
}

TEST(SystemTime, UnixTimeIsReadAsAUtcCalendar) {
  EXPECT_EQ(instantFromSystemClock(unixTime(1483228800.0)), Instant::fromUtc(2017, 1, 1));
  EXPECT_EQ(instantFromSystemClock(unixTime(0.0)), Instant::fromUtc(1970, 1, 1));
  // 2026-12-18T02:48:01.25Z
  const Instant t = instantFromSystemClock(unixTime(1797562081.25));
  EXPECT_NEAR((t - Instant::fromUtc(2026, 12, 18, 2, 48, 1.25)).toSeconds(), 0.0, 1e-6);
}

TEST(SystemTime, ALeapSecondLiesBetweenTheUnixSecondsAroundIt) {
  const Instant before = instantFromSystemClock(unixTime(1483228799.0));
  const Instant after = instantFromSystemClock(unixTime(1483228800.0));
  EXPECT_DOUBLE_EQ((after - before).toSeconds(), 2.0);
}

TEST(ReprocessWindow, YesterdayIsThePreviousUtcDay) {
  Instant a, b;
  reprocessWindow("yesterday", Instant::fromUtc(2026, 12, 18, 0, 0, 10.0), a, b);
  EXPECT_EQ(a, Instant::fromUtc(2026, 12, 17));
  EXPECT_EQ(b, Instant::fromUtc(2026, 12, 18));
  // Late in the day: still the day before.
  reprocessWindow("yesterday", Instant::fromUtc(2026, 12, 18, 23, 59, 59.5), a, b);
  EXPECT_EQ(a, Instant::fromUtc(2026, 12, 17));
  // Across a leap second (2016-12-31 has 86401 s): the window is that whole UTC day.
  reprocessWindow("yesterday", Instant::fromUtc(2017, 1, 1, 2), a, b);
  EXPECT_EQ(a, Instant::fromUtc(2016, 12, 31));
  EXPECT_EQ(b, Instant::fromUtc(2017, 1, 1));
  EXPECT_DOUBLE_EQ((b - a).toSeconds(), 86401.0);
}

TEST(ReprocessWindow, TodayAndAnIsoTimeRunToNow) {
  const Instant now = Instant::fromUtc(2026, 12, 18, 5, 30);
  Instant a, b;
  reprocessWindow("today", now, a, b);
  EXPECT_EQ(a, Instant::fromUtc(2026, 12, 18));
  EXPECT_EQ(b, now);
  reprocessWindow("2026-12-17T12:00:00Z", now, a, b);
  EXPECT_EQ(a, Instant::fromUtc(2026, 12, 17, 12));
  EXPECT_EQ(b, now);
}

TEST(ReprocessWindow, BadSinceSaysWhatItAccepts) {
  Instant a, b;
  const Instant now = Instant::fromUtc(2026, 12, 18, 5, 30);
  try {
    reprocessWindow("last week", now, a, b);
    FAIL() << "accepted 'last week'";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kInvalidArgument);
    EXPECT_NE(std::string(e.what()).find("yesterday"), std::string::npos) << e.what();
  }
  // A start after now is an empty window.
  EXPECT_THROW(reprocessWindow("2026-12-19T00:00:00Z", now, a, b), Error);
}

TEST(ReprocessJobParams, RoundTrip) {
  ReprocessRequest r;
  r.start = Instant::fromUtc(2007, 3, 21);
  r.stop = Instant::fromUtc(2007, 3, 22);
  r.satellite_ids = {3, 7};
  r.method = "sps";
  r.configuration = nlohmann::json::object();
  r.fit_tle = false;
  r.created_by = "ops";
  const ReprocessRequest back = reprocessRequestFromJobParams(reprocessJobParams(r));
  EXPECT_EQ(back.start, r.start);
  EXPECT_EQ(back.stop, r.stop);
  EXPECT_EQ(back.satellite_ids, r.satellite_ids);
  EXPECT_EQ(back.method, "sps");
  EXPECT_EQ(back.configuration, nlohmann::json::object());
  EXPECT_FALSE(back.fit_tle);
  EXPECT_EQ(back.created_by, "ops");
}

}  // namespace
}  // namespace ogns::api
