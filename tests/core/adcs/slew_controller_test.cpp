// Seed 000 Sec. 5.3 (RSS slew controller): the Eq. 5.16 trajectory and the
// proportional-gain tuning of Tables 11-12.
#include "core/adcs/slew_controller.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include <gtest/gtest.h>

namespace ogns::adcs {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
constexpr double kRpm = 2.0 * 3.14159265358979323846 / 60.0;

// Seed 000 Sec. 5.3.2 / Fig. 22: 20 deg at 0.1 deg/s^2 peaks at 1.41 deg/s and
// returns to rest at 0. Tolerance: 1e-9 on the angles (Eq. 5.16 is exact for
// piecewise-constant acceleration), 0.5 % on the seed's rounded 1.41 deg/s.
TEST(AdcsSlewRef, Eq516TrajectoryPeakRate) {
  const SlewReference r = slewTrajectoryEq516({});
  double rmax = 0.0, rdmax = 0.0;
  for (std::size_t k = 0; k < r.t_s.size(); ++k) {
    rmax = std::max(rmax, r.r_rad[k]);
    rdmax = std::max(rdmax, std::abs(r.rdot_radps[k]));
  }
  EXPECT_NEAR(rmax, 20.0 * kDeg, 1e-9);
  EXPECT_NEAR(rdmax / kDeg, 1.414, 0.005 * 1.414);
  EXPECT_NEAR(r.r_rad.back(), 0.0, 1e-9);
  SlewTrajectoryOptions o;
  o.slew_angle_rad = 30.0 * kDeg;
  const SlewReference r30 = slewTrajectoryEq516(o);
  double rd30 = 0.0;
  for (double v : r30.rdot_radps) rd30 = std::max(rd30, std::abs(v));
  EXPECT_NEAR(rd30 / kDeg, 1.732, 0.005 * 1.732);  // Sec. 5.3.5: 1.732 deg/s
  o.accel_radps2 = 0.0;
  EXPECT_THROW(slewTrajectoryEq516(o), std::exception);
}

// Seed 000 Tables 11-12 (l. 1397-1413): K_p = 1 ... 5000 mA/deg on the
// 20 deg there-and-back trajectory (0.1 deg/s^2), LORIS wheel of Table 7
// (-500 mA row), I_RSS = 2.605e-2 kg m^2, 850 mA limit (Table 12 test 5).
// The seed gives neither its control step nor its loop delay: here the 10 ms
// of the identification (Eq. 5.15's Ts, Sec. 5.2.4), 4 samples (40 ms ~ the
// OBC's 39 ms raw sample period) between measurement and current, and a
// 10-sample (0.1 s) moving standard deviation. The stability loss between
// 1e3 and 5e3 needs that delay: without it 5e3 is stable (bench/RESULTS.md).
// Tolerances: max error at 1e3 (and 100) within 25 % (issue 15); stability:
// max current std at 1e3 < 10 mA (seed 2.43) and at 5e3 > 10 x that of 1e3
// (seed 151.36 vs 2.43). Tests 1-2 (max error 29.4, 23.8 deg > the 20 deg
// trajectory's amplitude: a barely moving platform cannot lag by more than
// r) match the 30 deg trajectory of Sec. 5.3.5 instead: checked on it, 25 %.
struct SeedRow { double kp, err, std_mA, i_mA, rpm, mean; };
constexpr SeedRow kSeed[] = {{1, 29.4, 0.05, -29.4, -14.2, 14.78},      {10, 23.8, 0.53, -238.2, -191.0, 8.824},
                             {100, 4.14, 1.58, -414.3, -751.3, 0.1546}, {1000, 0.421, 2.43, 421.1, 766.9, 1.783e-3},
                             {5000, 0.443, 151.36, -850.0, -1425.2, 4.427e-4}};

SlewRunResult runSeed(double kp_mA_per_deg, double angle_deg) {
  SlewTrajectoryOptions to;
  to.slew_angle_rad = angle_deg * kDeg;
  if (const char* a = std::getenv("OGNS_SLEW_DT")) to.dt_s = std::atof(a);  // tuning aids
  SlewRunOptions ro;
  ro.delay_samples = 4;
  if (const char* a = std::getenv("OGNS_SLEW_DELAY")) ro.delay_samples = std::atoi(a);
  ro.kp_A_per_rad = kp_mA_per_deg * 1e-3 / kDeg;
  return simulateSlewP(SlewPlant{}, slewTrajectoryEq516(to), ro);
}

TEST(AdcsSlewRef, Tables11And12Tuning) {
  SlewRunResult r20[5], r30[5];
  for (double ang : {20.0, 30.0}) {
    std::printf("%.0f deg trajectory\nKp[mA/deg]  max err seed/ogns [deg]  mean err seed/ogns signed (|eps|)  "
                "max i seed/ogns [mA]  max std seed/ogns [mA]  max w seed/ogns [rpm]\n", ang);
    for (int t = 0; t < 5; ++t) {
      const SlewRunResult r = runSeed(kSeed[t].kp, ang);
      (ang == 20.0 ? r20 : r30)[t] = r;
      std::printf("%6.0f  %7.3f / %7.3f  %9.3e / %9.3e (%9.3e)  %7.1f / %7.1f  %7.2f / %7.2f  %7.1f / %7.1f\n",
                  kSeed[t].kp, kSeed[t].err, r.max_error_rad / kDeg, kSeed[t].mean, r.mean_error_rad / kDeg,
                  r.mean_abs_error_rad / kDeg, kSeed[t].i_mA, 1e3 * r.max_current_signed_A, kSeed[t].std_mA,
                  1e3 * r.max_current_std_A, kSeed[t].rpm, r.max_wheel_signed_radps / kRpm);
      EXPECT_LT(std::abs(r.final_momentum_Nms), 1e-12);  // friction is internal: H stays 0
    }
  }
  EXPECT_NEAR(r20[3].max_error_rad / kDeg, 0.421, 0.25 * 0.421);
  EXPECT_NEAR(r20[2].max_error_rad / kDeg, 4.14, 0.25 * 4.14);
  EXPECT_LT(r20[3].max_current_std_A, 10e-3);
  EXPECT_GT(r20[4].max_current_std_A, 10.0 * r20[3].max_current_std_A);
  EXPECT_NEAR(r30[0].max_error_rad / kDeg, 29.4, 0.25 * 29.4);
  EXPECT_NEAR(r30[1].max_error_rad / kDeg, 23.8, 0.25 * 23.8);
  // Where between 1e3 and 5e3 stability goes: first K_p of a 250 mA/deg grid
  // whose max current std exceeds 10 x that of 1e3.
  double kp_loss = -1.0;
  for (double kp = 1250.0; kp <= 5000.0; kp += 250.0)
    if (runSeed(kp, 20.0).max_current_std_A > 10.0 * r20[3].max_current_std_A) { kp_loss = kp; break; }
  std::printf("loss of stability (max std > 10 x K_p=1e3's) first at K_p = %.0f mA/deg\n", kp_loss);
  EXPECT_GT(kp_loss, 1000.0);
  EXPECT_LE(kp_loss, 5000.0);
}

}  // namespace
}  // namespace ogns::adcs
