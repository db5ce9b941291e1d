#include "core/attitude/environment.h"

#include <algorithm>
#include <cmath>

#include "core/attitude/earth_shadow.h"
#include "core/attitude/sun_direction.h"
#include "core/error.h"
#include "core/frames/gcrs.h"

namespace ogns::attitude {

namespace {

ReferenceVectors assemble(const Instant& t, const Eigen::Vector3d& r_N, const Eigen::Vector3d& v_N,
                          const Eigen::Matrix3d& gcrs_to_itrf, const Eigen::Vector3d& sun_N, const IgrfModel& igrf) {
  ReferenceVectors out;
  out.t = t;
  out.r_N = r_N;
  out.v_N = v_N;
  out.B_N = gcrs_to_itrf.transpose() * igrf.fieldItrf(gcrs_to_itrf * r_N, t);
  const Eigen::Vector3d to_sun = sun_N - r_N;
  out.sun_distance_m = to_sun.norm();
  out.s_sun_N = to_sun / out.sun_distance_m;
  out.sunlit_fraction = sunlitFraction(r_N, sun_N);
  return out;
}

}  // namespace

ReferenceVectors referenceVectors(const Instant& t, const Eigen::Vector3d& r_N, const Eigen::Vector3d& v_N,
                                  const IgrfModel& igrf, const EarthOrientation& eop) {
  return assemble(t, r_N, v_N, gcrsToItrfMatrix(t, eop), sunPositionGcrsPrecise(t), igrf);
}

std::vector<ReferenceVectors> referenceVectorsAlong(const std::vector<Instant>& t,
                                                    const std::vector<Eigen::Vector3d>& r_N,
                                                    const std::vector<Eigen::Vector3d>& v_N, const IgrfModel& igrf,
                                                    const EarthOrientation& eop) {
  if (r_N.size() != t.size() || v_N.size() != t.size()) {
    throw Error(ErrorCode::kInvalidArgument, "referenceVectorsAlong: times, positions and velocities differ in length",
                {.field = "r_N", .expected = std::to_string(t.size()), .got = std::to_string(r_N.size())});
  }
  std::vector<ReferenceVectors> out;
  out.reserve(t.size());
  if (t.empty()) return out;
  EnvironmentKnots knots(*std::min_element(t.begin(), t.end()));
  for (std::size_t i = 0; i < t.size(); ++i) {
    const EnvironmentKnots::At k = knots.at(t[i]);
    out.push_back(assemble(t[i], r_N[i], v_N[i], gcrsToItrfMatrix(t[i], eop, k.q_cirs_gcrs), k.sun_N, igrf));
  }
  return out;
}

const EnvironmentKnots::Knot& EnvironmentKnots::knot(long k) {
  for (auto it = knots_.rbegin(); it != knots_.rend(); ++it) {
    if (it->first == k) return it->second;
  }
  const Instant tk = origin_ + Duration::seconds(static_cast<double>(k) * kEnvironmentKnotSeconds);
  knots_.emplace_back(k, Knot{celestialToIntermediateMatrix(tk), sunPositionGcrsPrecise(tk)});
  return knots_.back().second;
}

EnvironmentKnots::At EnvironmentKnots::at(const Instant& t) {
  const double x = (t - origin_).toSeconds() / kEnvironmentKnotSeconds;
  const long k0 = static_cast<long>(std::floor(x));
  const double f = x - static_cast<double>(k0);
  const Knot a = knot(k0);  // copies: knot() may grow the vector
  const Knot& b = knot(k0 + 1);
  return At{f < 0.5 ? a.q : b.q, (1.0 - f) * a.sun + f * b.sun};
}

}  // namespace ogns::attitude
