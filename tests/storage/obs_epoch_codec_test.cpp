// The packed observation epoch round-trips bit for bit (values, blanks,
// LLI/SSI, the exact time tag) and refuses damaged blobs with a clear error.

#include "storage/obs_epoch_codec.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "core/error.h"

namespace ogns::storage {
namespace {

ObservationEpoch sampleEpoch() {
  ObservationEpoch ep;
  ep.reset(5);
  // A time tag with a sub-microsecond fraction that a double of GPS seconds cannot hold exactly.
  ep.t = Instant::fromGpsSinceEpoch(Duration::fromParts(858556800, 0.1234567));
  const auto a = ep.addSatellite({GnssSystem::kGps, 1});
  const auto b = ep.addSatellite({GnssSystem::kGps, 31});
  const auto c = ep.addSatellite({GnssSystem::kGlonass, 24});
  ep.at(a, 0) = {125648581.66556, 1, 6};
  ep.at(a, 2) = {23910130.015, 0, 0};
  ep.at(b, 4) = {-0.001, 7, 9};
  ep.at(c, 1).lli = 1;  // a blank value that still carries a loss-of-lock flag
  return ep;
}

TEST(ObsEpochCodec, RoundTripIsBitExact) {
  const ObservationEpoch in = sampleEpoch();
  std::vector<unsigned char> blob;
  packObservationEpoch(in, blob);
  ObservationEpoch out;
  out.reset(2);
  out.addSatellite({GnssSystem::kGalileo, 3});  // stale content must be replaced
  unpackObservationEpoch(blob.data(), blob.size(), out);
  EXPECT_EQ(out.t, in.t);
  EXPECT_EQ(out.t.sinceGpsEpoch().fraction(), in.t.sinceGpsEpoch().fraction());
  ASSERT_EQ(out.stride, in.stride);
  ASSERT_EQ(out.satellites, in.satellites);
  ASSERT_EQ(out.values.size(), in.values.size());
  for (std::size_t i = 0; i < in.values.size(); ++i) {
    const ObsValue& x = in.values[i];
    const ObsValue& y = out.values[i];
    if (std::isnan(x.value)) {
      EXPECT_TRUE(std::isnan(y.value)) << i;
    } else {
      EXPECT_EQ(std::memcmp(&x.value, &y.value, sizeof(double)), 0) << i;
    }
    EXPECT_EQ(x.lli, y.lli) << i;
    EXPECT_EQ(x.ssi, y.ssi) << i;
  }
  // 1 + 16 + 1 + 2 header, 3 x 2 ids, 3 x 1 mask, 4 slots x 9 bytes.
  EXPECT_EQ(blob.size(), 20u + 6u + 3u + 4u * 9u);
}

TEST(ObsEpochCodec, EmptyEpochAndWideStride) {
  ObservationEpoch e;
  e.reset(0);
  std::vector<unsigned char> blob;
  packObservationEpoch(e, blob);
  ObservationEpoch out;
  unpackObservationEpoch(blob.data(), blob.size(), out);
  EXPECT_EQ(out.size(), 0u);

  ObservationEpoch wide;
  wide.reset(17);  // three mask bytes
  const auto i = wide.addSatellite({GnssSystem::kGalileo, 12});
  wide.at(i, 16) = {42.0, 0, 3};
  packObservationEpoch(wide, blob);
  unpackObservationEpoch(blob.data(), blob.size(), out);
  EXPECT_EQ(out.at(0, 16).value, 42.0);
  EXPECT_EQ(out.at(0, 16).ssi, 3);
  EXPECT_FALSE(out.at(0, 15).present());
}

TEST(ObsEpochCodec, DamagedBlobsAreRefusedWithAClearError) {
  std::vector<unsigned char> blob;
  packObservationEpoch(sampleEpoch(), blob);
  ObservationEpoch out;
  for (std::size_t cut : {std::size_t{0}, std::size_t{5}, std::size_t{19}, blob.size() - 1}) {
    try {
      unpackObservationEpoch(blob.data(), cut, out);
      FAIL() << "truncated at " << cut;
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ErrorCode::kDatabase);
      EXPECT_NE(std::string(e.what()).find("corrupt"), std::string::npos) << e.what();
    }
  }
  std::vector<unsigned char> longer = blob;
  longer.push_back(0);
  EXPECT_THROW(unpackObservationEpoch(longer.data(), longer.size(), out), Error);
  std::vector<unsigned char> future = blob;
  future[0] = 9;
  try {
    unpackObservationEpoch(future.data(), future.size(), out);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("upgrade ogns"), std::string::npos);
  }
}

}  // namespace
}  // namespace ogns::storage
