// Velocity from displacements (finite differences, TDCP) and Doppler, on a
// free-fall orbit propagated independently (inertial two-body + J2, RK4 at
// 1 s, rotated into Earth-fixed axes: tests/core/gnss/sps_scenario.h).
#include "core/gnss/velocity.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/gnss/gps_constants.h"
#include "tests/core/gnss/sps_scenario.h"

namespace ogns {
namespace {

TEST(Velocity, EndpointCorrectionRemovesTheHalfIntervalLag) {
  const test::LeoOrbit orbit(120.0);
  for (double dt : {1.0, 10.0, 30.0}) {
    const test::ReceiverState a = orbit.at(50.0), b = orbit.at(50.0 + dt);
    const Eigen::Vector3d dr = b.r - a.r;
    const double lag = (dr / dt - b.v).norm();
    const double corrected = (endpointVelocity(dr, dt, a.r, b.r, true) - b.v).norm();
    // The mean velocity lags by ~ |a| dt / 2 (8.4 m/s^2 in LEO): 42 m/s at 10 s.
    EXPECT_NEAR(lag, 8.4 * dt / 2.0, 0.15 * 8.4 * dt / 2.0) << dt;
    EXPECT_LT(corrected, dt < 20 ? 1e-4 : 2e-3) << dt;  // the free-fall model takes it out
  }
  // Ground receivers: the mean velocity, no dynamics.
  const Eigen::Vector3d dr(1.0, 2.0, 3.0);
  EXPECT_EQ(endpointVelocity(dr, 2.0, Eigen::Vector3d::Zero(), dr, false), dr / 2.0);
}

// GPS satellites as fixed points 20,000 km away (their motion is known and
// cancels in the model), the receiver on the orbit.
struct Tdcp {
  std::vector<Eigen::Vector3d> sats;
  Tdcp() {
    for (int i = 0; i < 8; ++i) {
      const double az = 0.8 * i, el = 0.2 + 0.17 * i;
      sats.push_back(2.66e7 * Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)));
    }
  }
  std::vector<TdcpObservation> make(const Eigen::Vector3d& r0, const Eigen::Vector3d& r1, double dclock_m) const {
    std::vector<TdcpObservation> out;
    for (std::size_t i = 0; i < sats.size(); ++i) {
      TdcpObservation o;
      o.r_sat_prev_itrf_m = sats[i];
      o.r_sat_itrf_m = sats[i] + Eigen::Vector3d(30.0, -20.0, 10.0);  // the satellite moved too
      o.dsat_clock_m = 0.3 * static_cast<double>(i);                 // and its clock drifted
      o.dphase_m = (o.r_sat_itrf_m - r1).norm() - (o.r_sat_prev_itrf_m - r0).norm() + dclock_m - o.dsat_clock_m;
      out.push_back(o);
    }
    return out;
  }
};

TEST(Velocity, TdcpRecoversTheDisplacementAndExcludesACycleSlip) {
  const test::LeoOrbit orbit(60.0);
  const test::ReceiverState a = orbit.at(10.0), b = orbit.at(20.0);
  const Tdcp t;
  std::vector<TdcpObservation> obs = t.make(a.r, b.r, 12.5);
  const Eigen::Vector3d dr_true = b.r - a.r;
  std::vector<std::uint8_t> act(obs.size(), 1);
  std::vector<double> res(obs.size());
  const ChiSquareThresholds thr(1e-3);
  // Exact previous fix, first guess of r(k) 5 m off: dr to a tenth of a millimetre.
  VelocityFit f = estimateTdcp(obs, a.r, b.r + Eigen::Vector3d(4.0, 3.0, 0.0), RaimOptions{}, thr, act, res);
  ASSERT_TRUE(f.ok);
  EXPECT_LT(((f.r_m - a.r) - dr_true).norm(), 1e-4);
  EXPECT_NEAR(f.clock_m, 12.5, 1e-4);
  EXPECT_EQ(f.fde.excluded, 0);
  // The previous fix 3 m off (a code fix): it enters only through the change
  // of the lines of sight over the interval (76 km / 20,000 km here), i.e.
  // below 3 m x 4e-3 = 1.2 cm in dr, ~1 mm/s in velocity.
  const Eigen::Vector3d r_prev = a.r + Eigen::Vector3d(2.0, -2.0, 1.0);
  std::fill(act.begin(), act.end(), 1);
  f = estimateTdcp(obs, r_prev, b.r, RaimOptions{}, thr, act, res);
  ASSERT_TRUE(f.ok);
  EXPECT_LT(((f.r_m - r_prev) - dr_true).norm(), 1.2e-2);
  // A one-cycle L1 slip on satellite 3: excluded, the rest unchanged.
  obs[3].dphase_m += gps::kWavelengthL1;
  std::fill(act.begin(), act.end(), 1);
  f = estimateTdcp(obs, a.r, b.r, RaimOptions{}, thr, act, res);
  ASSERT_TRUE(f.ok);
  EXPECT_EQ(f.fde.excluded, 1);
  EXPECT_NEAR(res[3], gps::kWavelengthL1, 1e-4);  // the slip shows in full in the excluded residual
  EXPECT_EQ(act[3], 0);
  EXPECT_LT(((f.r_m - a.r) - dr_true).norm(), 1e-4);
}

TEST(Velocity, DopplerOfAStaticReceiverIsZero) {
  const Eigen::Vector3d site = test::groundSite().r;
  std::vector<DopplerObservation> obs;
  const double drift = 0.7;  // receiver clock drift x c [m/s]
  for (int i = 0; i < 7; ++i) {
    DopplerObservation d;
    const double az = 0.9 * i, el = 0.3 + 0.15 * i;
    const Eigen::Vector3d up = site.normalized();
    const Eigen::Vector3d east = Eigen::Vector3d::UnitZ().cross(up).normalized(), north = up.cross(east);
    const Eigen::Vector3d los = std::cos(el) * (std::sin(az) * east + std::cos(az) * north) + std::sin(el) * up;
    d.r_sat_itrf_m = site + 2.1e7 * los;
    d.v_sat_itrf_mps = 3000.0 * Eigen::Vector3d(std::sin(i), std::cos(i), 0.3);
    d.sat_clock_drift_mps = 0.01 * i;
    const Eigen::Vector3d e = (d.r_sat_itrf_m - site).normalized();
    const double we = gps::kOmegaEarth, c = gps::kSpeedOfLight;
    const Eigen::Vector3d& rs = d.r_sat_itrf_m;
    const Eigen::Vector3d& vs = d.v_sat_itrf_mps;
    const double sagnac = we / c * (vs.y() * site.x() - vs.x() * site.y());
    d.range_rate_mps = (e.dot(vs) + drift - d.sat_clock_drift_mps + sagnac) / (1.0 + e.dot(vs) / c);
    (void)rs;
    obs.push_back(d);
  }
  std::vector<std::uint8_t> act(obs.size(), 1);
  std::vector<double> res(obs.size());
  const VelocityFit f = estimateVelocityDoppler(obs, site, Eigen::Vector3d::Zero(), RaimOptions{},
                                                ChiSquareThresholds(1e-3), act, res);
  ASSERT_TRUE(f.ok);
  EXPECT_LT(f.v_mps.norm(), 1e-6);
  EXPECT_NEAR(f.clock_m, drift, 1e-6);
}

}  // namespace
}  // namespace ogns
