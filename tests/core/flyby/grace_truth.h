#pragma once
// TEST-ONLY helpers for the flyby tests on the real GRACE-A day
// (shared/data/grace-a-2007-080, 2007-03-21, GPS time): the JPL truth orbit
// as an ItrfEphemeris and the 23 targets of tests/data/targets/cities23.csv.

#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "core/flyby/sampled_ephemeris.h"
#include "core/flyby/target_list.h"
#include "tests/support/sp3_truth_reader.h"
#include "tests/support/test_data.h"

namespace ogns::test {

inline constexpr const char* kGraceTruthSp3 = "grace-a-2007-080/GRAA_07_080.sp3.gz";

// 2007-03-21T00:00:00 GPS .. 2007-03-22T00:00:00 GPS.
inline Instant graceDayStart() { return Instant::fromCalendar({2007, 3, 21, 0, 0, 0.0}, TimeScale::kGps); }
inline Instant graceDayStop() { return graceDayStart() + Duration::days(1); }

// The truth (SP3, 60 s, positions only), Lagrange order 9.
inline std::unique_ptr<SampledEphemeris> loadGraceTruth() {
  const Sp3Truth truth = readSp3TruthPositions(sharedData(kGraceTruthSp3), "L09");
  std::vector<TimedStateItrf> samples;
  samples.reserve(truth.positions.size());
  for (const Sp3TruthPosition& p : truth.positions)
    samples.push_back({p.t, {p.r_itrf_m, Eigen::Vector3d::Zero()}, false});
  return std::make_unique<SampledEphemeris>(std::move(samples), "truth L09 (GRAA_07_080.sp3)",
                                            OrbitInterpolationOptions{}, 60.0);
}

inline std::string readWholeFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline std::vector<Target> loadCities23(double mask_rad = 0.0) {
  const std::string path = testData("targets/cities23.csv");
  return parseTargetList(readWholeFile(path), path, mask_rad);
}

}  // namespace ogns::test
