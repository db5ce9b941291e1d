// Closed-loop ADCS runs in the seed-001 environment (IGRF-14 from the IAGA
// table, hence the ingest binary): the detumbling comparison of seed 001
// Table 7.16 and the nadir-pointing figures of Sec. 7.3. Estimator in the
// loop: the truth attitude and rate (said in every summary line).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "core/adcs/adcs_simulator.h"
#include "core/attitude/rigid_body.h"
#include "ingest/igrf_coefficients_reader.h"
#include "tests/support/adcs_environment.h"
#include "tests/support/test_data.h"

namespace ogns::adcs {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

const attitude::IgrfModel& igrf() {
  static const std::unique_ptr<attitude::IgrfModel> m = std::make_unique<attitude::IgrfModel>(
      ingest::readIgrfCoefficients(test::sharedData("igrf/igrf14coeffs.txt")));
  return *m;
}

AdcsScenario base() {
  AdcsScenario sc;
  sc.inertia_B = attitude::istsat1InertiaStowed();
  sc.residual_dipole_B = Eigen::Vector3d(0.005, 0.0, 0.0) ;  // Table 7.3 <m_r> = 5 mA m^2
  return sc;
}

// Seed 001 Table 7.16 (l. 1762-1775). Table 7.15 itself is an image lost in
// the seed's text; its conditions are taken from the words of Sec. 7.2
// (l. 1749): case 1 "one low rate for a quick assessment of the most probable
// case" (no figure: 8 deg/s here, a guess), cases 2-3 "the established limit
// rate magnitude" -- 30 deg/s, the only limit the seed establishes (Sec. 1.2,
// l. 328: "stop tumbling from at least 30 deg/s") -- "with different
// directions of rotation and different initial attitudes", case 4 a third
// such direction and attitude in a 15 deg inclination orbit. Directions and attitudes are not given (ogns's
// choice below). Delta-t: time to |omega_BO| < 5 deg/s (Sec. 6.2); Delta-E:
// magnetorquer electrical energy until then (P = |D| V^2/R per coil; the
// bang-bang B-dot normalised, controllers.h). Control period 2 s (Sec. 7.3:
// "the 2 s used in detumbling"). A comparison, not a reproduction: the test
// checks that B-dot and gyro feedback detumble within 3 orbits and that the
// bang-bang draws the seed's 37-39 mW (its energy over its time) within 25 %.
TEST(AdcsClosedLoopIntegration, DetumblingTable716) {
  OGNS_REQUIRE_SHARED("igrf/igrf14coeffs.txt");
  struct Case { Eigen::Vector3d w; Eigen::Vector3d rotvec; double incl; };
  const Case cases[] = {{Eigen::Vector3d(1, 1, 1).normalized() * 8.0 * kDeg, Eigen::Vector3d::Zero(), -1.0},
                        {Eigen::Vector3d(0, 0, 1) * 30.0 * kDeg, Eigen::Vector3d(0.3, 0.0, 0.0), -1.0},
                        {Eigen::Vector3d(1, -1, 0.5).normalized() * 30.0 * kDeg, Eigen::Vector3d(0, 1.0, 0.5), -1.0},
                        {Eigen::Vector3d(0.5, 1, -1).normalized() * 30.0 * kDeg, Eigen::Vector3d(-0.5, 0.0, 1.0), 15.0 * kDeg}};
  const double seed_dt[4][3] = {{217, 1006, 230}, {17182, 2094, 7170}, {390, 4030, 392}, {332, 2255, 313}};
  const double seed_dE[4][3] = {{50, 38, 47}, {774, 82, 485}, {161, 150, 133}, {132, 84, 105}};
  const char* names[3] = {"B-dot", "bang-bang", "gyro"};
  std::printf("estimator: truth attitude and rate\ncase law        dt seed/ogns [s]    dE seed/ogns [J]\n");
  for (int c = 0; c < 4; ++c) {
    const auto E = test::seed001Environment(igrf(), 4.0, 2.0, cases[c].incl);
    for (int l = 0; l < 3; ++l) {
      AdcsScenario sc = base();
      sc.control_period_s = 2.0;
      sc.substeps = 10;
      sc.pointing = false;
      sc.detumble_law = static_cast<DetumbleLaw>(l);
      sc.q0_BN = attitude::quaternionFromRotationVector(cases[c].rotvec);
      sc.omega0_BN_B = cases[c].w;
      const AdcsResult r = simulateAdcs(sc, E.env, E.orbital_period_s, valladoDensity);
      std::printf("%d    %-9s  %6.0f / %6.0f     %5.0f / %7.1f\n", c + 1, names[l], seed_dt[c][l],
                  r.summary.detumble_time_s, seed_dE[c][l], r.summary.detumble_energy_J);
      if (l != 1) {  // bang-bang at D = 0.1 may need more than the 4-orbit span (reported as -1)
        EXPECT_GT(r.summary.detumble_time_s, 0.0) << "case " << c + 1 << " " << names[l];
        EXPECT_LT(r.summary.detumble_time_s, 3.0 * E.orbital_period_s) << "case " << c + 1 << " " << names[l];
      } else {
        const double p = r.summary.total_energy_J / (static_cast<double>(E.env.size() - 1) * 2.0);
        std::printf("     bang-bang mean power %.1f mW (seed 37-39 mW)\n", 1e3 * p);
        EXPECT_NEAR(p, 0.038, 0.25 * 0.038);
      }
    }
  }
}

void printPointing(const char* name, const AdcsSummary& s) {
  std::printf("%s [%s]: after orbit 1: %.2f %% < 20 deg, %.2f %% < 10 deg, %.2f %% < 5 deg; mean %.2f mW, peak %.1f mW, "
              "mean after orbit 1 %.2f mW\n",
              name, s.estimator.c_str(), 100 * s.within20_after_first_orbit, 100 * s.within10_after_first_orbit,
              100 * s.within5_after_first_orbit, 1e3 * s.mean_power_W, 1e3 * s.peak_power_W,
              1e3 * s.mean_power_after_first_orbit_W);
}

// Seed 001 Sec. 7.3 (l. 1777-1800): 7 orbits at 0.5 s, PD from 1 deg/s,
// every disturbance. Seed: 99.7 / 87.45 / 54.30 % within 20/10/5 deg after
// the first orbit, 10.5 mW mean, 233.7 mW peak, 6.1 mW after stabilisation.
// Table 7.17's gains are lost; this runs ogns's default PD gains
// (OGNS_ADCS_PD_SWEEP="ke,kw;..." prints other pairs).
TEST(AdcsClosedLoopIntegration, NadirPointingSec73) {
  OGNS_REQUIRE_SHARED("igrf/igrf14coeffs.txt");
  const auto E = test::seed001Environment(igrf(), 7.0, 0.5);
  AdcsScenario sc = base();
  sc.start_in_pointing = true;
  sc.q0_BN = attitude::quaternionFromRotationVector(Eigen::Vector3d(0.2, -0.3, 0.4)) *
             lvlhAttitude(E.env[0].r_N, E.env[0].v_N);
  sc.omega0_BN_B = Eigen::Vector3d(1, 1, -1).normalized() * 1.0 * kDeg;
  if (const char* g = std::getenv("OGNS_ADCS_PD_SWEEP")) {  // "ke1,kw1;ke2,kw2;..." tuning aid
    std::string all(g);
    std::size_t pos = 0;
    while (pos < all.size()) {
      const std::size_t end = all.find(';', pos);
      const std::string item = all.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
      AdcsScenario t = sc;
      if (const char* d = std::getenv("OGNS_ADCS_DIST")) {  // subset of "gg,aero,res,srp" to keep
        const std::string ds(d);
        if (ds.find("res") == std::string::npos) t.residual_dipole_B.setZero();
        t.aerodynamic = ds.find("aero") != std::string::npos;
        t.solar_pressure = ds.find("srp") != std::string::npos;
        t.gravity_gradient = ds.find("gg") != std::string::npos;
      }
      std::sscanf(item.c_str(), "%lf,%lf", &t.pd_gains.k_e, &t.pd_gains.k_w);
      if (std::getenv("OGNS_ADCS_CP312")) t.aero.moving_cp_eq312a = true;
      if (const char* m = std::getenv("OGNS_ADCS_MEKF")) {  // 1: single-frame start; 2: started at the true q0
        t.estimator = AttitudeEstimatorKind::kMekf;
        if (const char* sd = std::getenv("OGNS_ADCS_SEED")) t.sensors.seed = std::strtoull(sd, nullptr, 10);
        if (std::atoi(m) == 2) {
          attitude::MekfConfig mc = attitude::MekfConfig::fromSensorModels(t.sensors.css, t.sensors.magnetometer, t.sensors.gyro);
          mc.q0_BN = t.q0_BN;
          mc.P0_att_sigma_rad = 0.02;
          t.mekf = mc;
        }
      }
      if (const char* c = std::getenv("OGNS_ADCS_INIT")) {  // "rx,ry,rz [rad], wx,wy,wz [deg/s]" from LVLH
        double v[6] = {0, 0, 0, 0, 0, 0};
        std::sscanf(c, "%lf,%lf,%lf,%lf,%lf,%lf", &v[0], &v[1], &v[2], &v[3], &v[4], &v[5]);
        t.q0_BN = attitude::quaternionFromRotationVector(Eigen::Vector3d(v[0], v[1], v[2])) *
                  lvlhAttitude(E.env[0].r_N, E.env[0].v_N);
        t.omega0_BN_B = Eigen::Vector3d(v[3], v[4], v[5]) * kDeg;
      }
      if (std::getenv("OGNS_ADCS_IDEAL")) t.ideal_torque_pointing = true;
      if (std::getenv("OGNS_ADCS_WBN")) t.pd_damp_inertial_rate = true;
      if (std::getenv("OGNS_ADCS_NADIR")) t.pd_nadir_only = true;
      if (std::getenv("OGNS_ADCS_ANGLE")) t.pd_nadir_angle_error = true;
      if (const char* c = std::getenv("OGNS_ADCS_EST")) t.dipole_estimator_time_s = std::atof(c);
      if (const char* c = std::getenv("OGNS_ADCS_LS")) {  // "window_periods,warmup_s,bias(0/1),forgetting"
        t.dipole_estimator = DipoleEstimatorKind::kLeastSquares;
        int bias = 0;
        std::sscanf(c, "%d,%lf,%d,%lf", &t.dipole_ls_window_periods, &t.dipole_ls_warmup_s, &bias, &t.dipole_ls_forgetting);
        t.dipole_ls_torque_bias = bias != 0;
      }
      if (const char* y = std::getenv("OGNS_ADCS_YAWD")) t.pd_nadir_yaw_damping = std::atof(y);
      if (const char* c = std::getenv("OGNS_ADCS_COMP")) t.dipole_compensation_B = std::atof(c) * t.residual_dipole_B;
      const AdcsResult rr = simulateAdcs(t, E.env, E.orbital_period_s, valladoDensity);
      printPointing(item.c_str(), rr.summary);
      std::printf("  estimate error after orbit 1: rms %.3f deg, max %.2f deg; valid from %.1f s\n",
                  rr.summary.estimate_error_rms_after_first_orbit_rad / kDeg,
                  rr.summary.estimate_error_max_after_first_orbit_rad / kDeg, rr.summary.estimator_valid_from_s);
      std::printf("  dipole estimate %.4f %.4f %.4f mA m^2, torque bias %.3g %.3g %.3g N m\n",
                  1e3 * rr.summary.dipole_estimate_B.x(), 1e3 * rr.summary.dipole_estimate_B.y(),
                  1e3 * rr.summary.dipole_estimate_B.z(), rr.summary.torque_bias_estimate_B.x(),
                  rr.summary.torque_bias_estimate_B.y(), rr.summary.torque_bias_estimate_B.z());
      if (std::getenv("OGNS_ADCS_TRACE"))
        for (std::size_t k = 0; k < rr.samples.size(); k += 600)
          std::printf("  t %6.0f  nadir %6.1f deg  att %6.1f deg  |w_BO| %.3f deg/s  P %.1f mW\n", rr.samples[k].t_s,
                      rr.samples[k].nadir_error_rad / kDeg, rr.samples[k].attitude_error_rad / kDeg,
                      rr.samples[k].omega_BO_B.norm() / kDeg, 1e3 * rr.samples[k].power_W);
      if (end == std::string::npos) break;
      pos = end + 1;
    }
  }
  const AdcsResult r = simulateAdcs(sc, E.env, E.orbital_period_s, valladoDensity);
  printPointing("ogns default PD", r.summary);
  // The same PD law with an ideal 3-axis torquer (no magnetic projection) at
  // k_e 1e-5, k_w 3e-4 holds nadir against every disturbance: the law, its
  // signs and the LVLH frame are right; the magnetorquer loop is what fails
  // (bench/RESULTS.md). Tolerance: >= 95 % within 10 deg (ogns's own goal).
  AdcsScenario ideal = sc;
  ideal.ideal_torque_pointing = true;
  ideal.pd_gains = {1e-5, 3e-4};
  const AdcsSummary si = simulateAdcs(ideal, E.env, E.orbital_period_s, valladoDensity).summary;
  printPointing("ideal torquer PD 1e-5,3e-4", si);
  EXPECT_GE(si.within10_after_first_orbit, 0.95);
  // ogns's own tuning on the same hardware (bench/RESULTS.md): point +z_B at
  // nadir with yaw free (pd_nadir_only), magnetic projection as the seed.
  // (a) residual dipole known and subtracted (calibrated on ground): k_e 3e-8,
  //     k_w 1e-5. Goal of issue 15: >= 95 % within 10 deg after orbit 1 at
  //     no more than the seed's 10.5 mW mean -- asserted.
  AdcsScenario known = sc;
  known.pd_nadir_only = true;
  known.pd_gains = {3e-8, 1e-5};
  known.dipole_compensation_B = known.residual_dipole_B;
  const AdcsSummary sk = simulateAdcs(known, E.env, E.orbital_period_s, valladoDensity).summary;
  printPointing("ogns nadir-only PD 3e-8,1e-5, residual dipole known", sk);
  EXPECT_GE(sk.within10_after_first_orbit, 0.95);
  EXPECT_LE(sk.mean_power_W, 10.5e-3);
  // (b) residual dipole unknown, learnt on board (dipole_estimator_time_s
  //     700 s, from zero): k_e 1e-7, k_w 3e-5. Asserted: the estimate
  //     converges to the true 5 mA m^2 within 2 %, and >= 85 % within 10 deg
  //     (measured 90.6 %; the landscape is sensitive to gains, see RESULTS).
  AdcsScenario learnt = sc;
  learnt.pd_nadir_only = true;
  learnt.pd_gains = {1e-7, 3e-5};
  learnt.dipole_estimator_time_s = 700.0;
  const AdcsSummary sl = simulateAdcs(learnt, E.env, E.orbital_period_s, valladoDensity).summary;
  printPointing("ogns nadir-only PD 1e-7,3e-5, residual dipole learnt on board (700 s)", sl);
  std::printf("  learnt dipole %.4f %.4f %.4f mA m^2 (true 5, 0, 0)\n", 1e3 * sl.dipole_estimate_B.x(),
              1e3 * sl.dipole_estimate_B.y(), 1e3 * sl.dipole_estimate_B.z());
  EXPECT_LT((sl.dipole_estimate_B - sc.residual_dipole_B).norm(), 0.02 * sc.residual_dipole_B.norm());
  EXPECT_GE(sl.within10_after_first_orbit, 0.85);
  // (c) residual dipole unknown, estimated on board by least squares on the
  //     rate change (core/adcs/dipole_estimator.h: 20 s windows, forgetting
  //     0.995 per window, used from 600 s), nadir-only PD k_e 7e-8, k_w 2e-5.
  //     Goal of issue 15 with the dipole NOT known: >= 95 % within 10 deg
  //     after orbit 1 at <= 10.5 mW mean (measured 99.2 %, 10.06 mW), and the
  //     estimate within 1 % of the true 5 mA m^2 (measured 0.01 %).
  AdcsScenario lsq = sc;
  lsq.pd_nadir_only = true;
  lsq.pd_gains = {7e-8, 2e-5};
  lsq.dipole_estimator = DipoleEstimatorKind::kLeastSquares;
  lsq.dipole_ls_window_periods = 40;
  lsq.dipole_ls_warmup_s = 600.0;
  lsq.dipole_ls_forgetting = 0.995;
  const AdcsSummary sq = simulateAdcs(lsq, E.env, E.orbital_period_s, valladoDensity).summary;
  printPointing("ogns nadir-only PD 7e-8,2e-5, residual dipole by on-board least squares", sq);
  std::printf("  LS dipole %.4f %.4f %.4f mA m^2 (true 5, 0, 0)\n", 1e3 * sq.dipole_estimate_B.x(),
              1e3 * sq.dipole_estimate_B.y(), 1e3 * sq.dipole_estimate_B.z());
  EXPECT_GE(sq.within10_after_first_orbit, 0.95);
  EXPECT_LE(sq.mean_power_W, 10.5e-3);
  EXPECT_LT((sq.dipole_estimate_B - sc.residual_dipole_B).norm(), 0.01 * sc.residual_dipole_B.norm());
  // (d) the same with the estimator in the loop: simulated ISTsat-1 sensors
  //     (200 nT magnetometer, MPU-9250 gyro, five photodiodes) into the
  //     sequential MEKF, single-frame start. The run starts in eclipse, so the
  //     filter initialises only at sunrise (~1950 s) and the PD only damps
  //     the rate until then; acquisition then takes most of an orbit.
  //     Measured 91.4 % within 10 deg (90.8-92.1 % over noise seeds 2-4),
  //     attitude estimate error 0.24 deg RMS after orbit 1; asserted >= 88 %
  //     and < 1 deg RMS. With the filter started at t = 0 (an attitude handed
  //     over, q0 within ~1 deg) the same loop holds 99.0 %: asserted >= 95 %,
  //     <= 10.5 mW.
  AdcsScenario mk = lsq;
  mk.estimator = AttitudeEstimatorKind::kMekf;
  const AdcsSummary sm = simulateAdcs(mk, E.env, E.orbital_period_s, valladoDensity).summary;
  printPointing("same, MEKF single-frame start", sm);
  std::printf("  sunlit fraction at t = 0: %.2f; MEKF valid from %.1f s; estimate error after orbit 1 rms %.3f deg, max %.2f deg; "
              "mag used %d, CSS used %d\n",
              E.env[0].sunlit_fraction, sm.estimator_valid_from_s, sm.estimate_error_rms_after_first_orbit_rad / kDeg,
              sm.estimate_error_max_after_first_orbit_rad / kDeg, sm.estimator_counts.mag_used, sm.estimator_counts.css_used);
  EXPECT_NE(sm.estimator.find("MEKF"), std::string::npos);
  EXPECT_GT(sm.estimator_valid_from_s, 0.0);
  EXPECT_GE(sm.within10_after_first_orbit, 0.88);
  EXPECT_LE(sm.mean_power_W, 10.5e-3);
  EXPECT_LT(sm.estimate_error_rms_after_first_orbit_rad, 1.0 * kDeg);
  AdcsScenario mk0 = mk;
  mk0.mekf = attitude::MekfConfig::fromSensorModels(mk.sensors.css, mk.sensors.magnetometer, mk.sensors.gyro);
  mk0.mekf->q0_BN = mk.q0_BN;
  mk0.mekf->P0_att_sigma_rad = 0.02;
  const AdcsSummary sm0 = simulateAdcs(mk0, E.env, E.orbital_period_s, valladoDensity).summary;
  printPointing("same, MEKF started at t = 0 from the true q0", sm0);
  EXPECT_GE(sm0.within10_after_first_orbit, 0.95);
  EXPECT_LE(sm0.mean_power_W, 10.5e-3);
  // Not reached: the seed's figures (see bench/RESULTS.md). Checked here: the
  // energy bookkeeping (mean power x span = energy; peak <= 3 coils at 0.8).
  const double span = static_cast<double>(E.env.size() - 1) * 0.5;
  EXPECT_NEAR(r.summary.mean_power_W * span, r.summary.total_energy_J, 1e-9 * r.summary.total_energy_J + 1e-12);
  EXPECT_LE(r.summary.peak_power_W, 3.0 * 0.8 * 3.3 * 3.3 / 42.0 + 1e-12);
  EXPECT_GE(r.summary.within20_after_first_orbit, r.summary.within10_after_first_orbit);
  EXPECT_GE(r.summary.within10_after_first_orbit, r.summary.within5_after_first_orbit);
}

}  // namespace
}  // namespace ogns::adcs
