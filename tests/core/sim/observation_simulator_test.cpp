// The simulated observations against the models they claim: thesis
// Algorithm 3.1 applied to a simulated pseudorange leaves exactly the
// injected errors; visibility, channels, on/off windows with TTFF, the
// receiver clock statistics, the noise levels, dual-frequency and Doppler
// consistency, and reproducibility.

#include "core/sim/observation_simulator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "core/error.h"
#include "core/frames/geodetic.h"
#include "core/gnss/gps_constants.h"
#include "core/gnss/gps_sensor_model.h"
#include "core/sim/mission_simulator.h"

namespace ogns::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kC = gps::kSpeedOfLight;

struct SimRun {
  std::vector<ObservationEpoch> epochs;
  std::vector<EpochTruth> truth;
};

MissionScenario shortScenario(double hours) {
  MissionScenario sc;
  sc.hours = hours;
  return sc;
}

SimRun simulate(MissionSimulator& sim) {
  SimRun r;
  sim.run([&](const ObservationEpoch& e, const EpochTruth& t) {
    r.epochs.push_back(e);
    r.truth.push_back(t);
  });
  return r;
}

void noiseless(ReceiverModel& rx) {
  rx.code_noise_scale = 0.0;
  rx.phase_noise_scale = 0.0;
  rx.multipath.sigma0_m = 0.0;
  rx.signal_in_space.sigma_m = 0.0;
  rx.ionosphere.enabled = false;
}

// The inverse of thesis Algorithm 3.1: applying Algorithm 3.1 (IS-GPS-200
// clock with relativity and T_GD for L1 C/A, transmission time from the
// pseudorange, Earth rotation with the geometric flight time from the true
// antenna position) to a simulated C1C gives rho' = |r_s' - r_ant| + c b +
// the injected errors. Tolerance 2 mm: the 1 mm rounding of the RINEX value
// and the transmission-time shift the errors themselves cause (10 m / c of
// satellite motion ~ 0.1 mm).
TEST(ObservationSimulator, Algorithm31LeavesExactlyTheInjectedErrors) {
  MissionSimulator sim(shortScenario(1.0));
  const SimRun r = simulate(sim);
  ASSERT_GT(r.epochs.size(), 300u);
  SensorModelOptions opt;
  opt.signal = GpsSignal::kL1CA;
  opt.flight_time = FlightTimeModel::kGeometric;
  const int c1 = sim.observationTypes().find(ObsCode('C', '1', 'C'));
  ASSERT_GE(c1, 0);
  double worst = 0.0, worst_pos = 0.0, sum_err2 = 0.0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < r.epochs.size(); ++k) {
    const ObservationEpoch& e = r.epochs[k];
    const EpochTruth& t = r.truth[k];
    ReceiverHint hint{t.r_antenna_itrf_m};
    for (std::size_t i = 0; i < e.size(); ++i) {
      const GpsObservable ob =
          computeGpsObservable(sim.gpsStore(), e.t, {e.satellites[i], e.at(i, c1).value}, opt, &hint);
      ASSERT_TRUE(ob.usable());
      const SimulatedObservation& so = t.observations[i];
      ASSERT_EQ(so.sat, e.satellites[i]);
      const double residual = ob.pseudorange_corrected_m - (ob.r_itrf_m - t.r_antenna_itrf_m).norm() - kC * t.clock_bias_s;
      worst = std::max(worst, std::abs(residual - so.errors.codeL1()));
      worst_pos = std::max(worst_pos, (ob.r_itrf_m - so.r_sat_m).norm());
      sum_err2 += so.errors.codeL1() * so.errors.codeL1();
      ++n;
    }
  }
  EXPECT_LT(worst, 2e-3);
  EXPECT_LT(worst_pos, 1e-3);
  // The errors are really there (ionosphere + SISRE + multipath + noise: metres).
  EXPECT_GT(std::sqrt(sum_err2 / static_cast<double>(n)), 0.5);
}

TEST(ObservationSimulator, NoiselessPseudorangesAreGeometryPlusClocks) {
  MissionScenario sc = shortScenario(0.5);
  noiseless(sc.receiver);
  MissionSimulator sim(sc);
  const SimRun r = simulate(sim);
  SensorModelOptions opt;
  opt.flight_time = FlightTimeModel::kGeometric;
  double worst = 0.0;
  for (std::size_t k = 0; k < r.epochs.size(); ++k) {
    ReceiverHint hint{r.truth[k].r_antenna_itrf_m};
    for (std::size_t i = 0; i < r.epochs[k].size(); ++i) {
      const auto ob = computeGpsObservable(sim.gpsStore(), r.epochs[k].t,
                                           {r.epochs[k].satellites[i], r.epochs[k].at(i, 0).value}, opt, &hint);
      worst = std::max(worst, std::abs(ob.pseudorange_corrected_m - (ob.r_itrf_m - hint.r_itrf_m).norm() -
                                       kC * r.truth[k].clock_bias_s));
    }
  }
  EXPECT_LT(worst, 1e-3);
}

TEST(ObservationSimulator, TrackedSatellitesAreVisibleAndCounted) {
  MissionScenario sc = shortScenario(3.0);
  sc.receiver.channels = 8;
  MissionSimulator sim(sc);
  const SimRun r = simulate(sim);
  const ObservationSimStats& st = sim.observationStats();
  std::int64_t obs = 0;
  for (std::size_t k = 0; k < r.epochs.size(); ++k) {
    obs += static_cast<std::int64_t>(r.epochs[k].size());
    EXPECT_LE(r.epochs[k].size(), 8u);
    for (const SimulatedObservation& o : r.truth[k].observations) {
      EXPECT_GE(o.elevation_rad, sc.receiver.elevation_mask_rad);
      EXPECT_GE(o.cn0_l1_dbhz, sc.receiver.signal.tracking_threshold_dbhz);
      // Elevation recomputed from the geometry.
      const Eigen::Vector3d up = r.truth[k].r_antenna_itrf_m.normalized();
      const double el = std::asin((o.r_sat_m - r.truth[k].r_antenna_itrf_m).normalized().dot(up));
      EXPECT_NEAR(el, o.elevation_rad, 1e-9);
    }
    for (std::size_t i = 1; i < r.epochs[k].size(); ++i) EXPECT_TRUE(r.epochs[k].satellites[i - 1] < r.epochs[k].satellites[i]);
  }
  EXPECT_EQ(obs, st.observations);
  EXPECT_EQ(st.epochs, 3 * 360 + 1);
  EXPECT_EQ(st.epochs_written, static_cast<std::int64_t>(r.epochs.size()));
  EXPECT_GT(st.no_channel, 0);  // 8 channels are sometimes too few
  EXPECT_GE(st.min_satellites, 4);
  EXPECT_GT(st.mean_satellites, 5.0);
  EXPECT_GT(st.below_mask, 0);
  EXPECT_EQ(st.no_ephemeris, 0);
  EXPECT_GT(st.arcs, 10);
}

TEST(ObservationSimulator, BelowHorizonTrackingStopsAtTheEarth) {
  MissionScenario sc = shortScenario(1.0);
  sc.receiver.elevation_mask_rad = -40.0 * kDeg;  // far below the 500 km horizon dip (-22 deg)
  sc.receiver.channels = 24;
  sc.receiver.signal.tracking_threshold_dbhz = 0.0;
  MissionSimulator sim(sc);
  const SimRun r = simulate(sim);
  EXPECT_GT(sim.observationStats().earth_blocked, 0);
  const double clear = kWgs84A + sc.receiver.earth_clearance_m;
  for (const EpochTruth& t : r.truth)
    for (const SimulatedObservation& o : t.observations) {
      const Eigen::Vector3d d = o.r_sat_m - t.r_antenna_itrf_m;
      const double s = std::clamp(-t.r_antenna_itrf_m.dot(d) / d.squaredNorm(), 0.0, 1.0);
      EXPECT_GE((t.r_antenna_itrf_m + s * d).norm(), clear);
    }
}

TEST(ObservationSimulator, OnWindowsAndTimeToFirstFix) {
  MissionScenario sc = shortScenario(2.0);
  const Instant t0 = sc.start;
  sc.receiver.on_windows = {{t0 + Duration::minutes(10), t0 + Duration::minutes(30)},
                            {t0 + Duration::minutes(60), t0 + Duration::minutes(70)}};
  sc.receiver.ttff_s = 180.0;
  MissionSimulator sim(sc);
  const SimRun r = simulate(sim);
  ASSERT_FALSE(r.epochs.empty());
  int in_first = 0, in_second = 0;
  for (std::size_t k = 0; k < r.epochs.size(); ++k) {
    const Instant t = r.truth[k].t_rx;
    const bool w1 = !(t < t0 + Duration::minutes(13)) && !(t > t0 + Duration::minutes(30));
    const bool w2 = !(t < t0 + Duration::minutes(63)) && !(t > t0 + Duration::minutes(70));
    ASSERT_TRUE(w1 || w2) << t.toIso8601(3);
    in_first += w1;
    in_second += w2;
    // The first epoch of each window starts new arcs (LLI bit 0 on L1C).
    const bool first_of_window = k == 0 || (r.truth[k].t_rx - r.truth[k - 1].t_rx).toSeconds() > 100.0;
    for (std::size_t i = 0; i < r.epochs[k].size(); ++i) {
      if (first_of_window) {
        EXPECT_TRUE(r.truth[k].observations[i].new_arc);
        EXPECT_EQ(r.epochs[k].at(i, 1).lli & 1, 1);
      }
    }
  }
  EXPECT_NEAR(in_first, 17 * 6 + 1, 1);  // 13..30 min at 10 s
  EXPECT_NEAR(in_second, 7 * 6 + 1, 1);
  const ObservationSimStats& st = sim.observationStats();
  EXPECT_NEAR(static_cast<double>(st.epochs_ttff), 2 * 18, 2);
  EXPECT_GT(st.epochs_off, 400);
}

// Receiver clock: the increments of the two-state model have the variances
// of thesis Sec. 3.4.3's Q_c (S_b = h0/2, S_f = 2 pi^2 h-2). 3600 samples:
// the variance estimates are good to ~2.4 % (1 sigma); tolerance 15 %.
TEST(ObservationSimulator, ReceiverClockIncrementsHaveTheModelVariance) {
  MissionScenario sc = shortScenario(1.0);
  sc.receiver.interval_s = 1.0;
  sc.receiver.clock.steering = ClockSteering::kFreeRunning;
  sc.receiver.channels = 4;
  MissionSimulator sim(sc);
  simulate(sim);
  const auto& c = sim.receiverClock();
  ASSERT_EQ(c.size(), 3601u);
  const double dt = 1.0, sb = sc.receiver.clock.sb(), sf = sc.receiver.clock.sf();
  double vb = 0.0, vf = 0.0;
  for (std::size_t k = 1; k < c.size(); ++k) {
    const double wb = (c[k].bias_s - c[k - 1].bias_s) * (1.0 + c[k - 1].drift_sps) - c[k - 1].drift_sps * dt;
    const double wf = c[k].drift_sps - c[k - 1].drift_sps;
    vb += wb * wb;
    vf += wf * wf;
  }
  vb /= static_cast<double>(c.size() - 1);
  vf /= static_cast<double>(c.size() - 1);
  EXPECT_NEAR(vb / (sb * dt + sf * dt * dt * dt / 3.0), 1.0, 0.15);
  EXPECT_NEAR(vf / (sf * dt), 1.0, 0.15);
  // Reception time = tag - b.
  EXPECT_EQ(c[10].t_rx, sc.start + Duration::seconds(10.0) - Duration::seconds(c[10].bias_s));
}

TEST(ObservationSimulator, MillisecondJumpsKeepTheClockNearGpsTime) {
  MissionScenario sc = shortScenario(6.0);
  sc.receiver.clock.initial_drift_sigma = 3e-7;  // a poorly calibrated TCXO: jumps every ~hour
  sc.receiver.interval_s = 30.0;
  MissionSimulator sim(sc);
  const SimRun r = simulate(sim);
  EXPECT_LE(sim.observationStats().max_abs_clock_bias_s, 0.5e-3 + 1e-6);
  EXPECT_GT(sim.observationStats().clock_jumps, 0);
  int jumps = 0;
  for (const EpochTruth& t : r.truth) jumps += t.clock_jump;
  EXPECT_GT(jumps, 0);
}

TEST(ObservationSimulator, CodeNoiseFollowsItsSigmaAndCn0FallsWithElevation) {
  MissionSimulator sim(shortScenario(4.0));
  const SimRun r = simulate(sim);
  double chi2 = 0.0, hi_cn0 = 0.0, lo_cn0 = 0.0;
  std::size_t n = 0, nh = 0, nl = 0;
  for (const EpochTruth& t : r.truth)
    for (const SimulatedObservation& o : t.observations) {
      const double z = o.errors.code_noise_l1_m / o.errors.sigma_code_l1_m;
      chi2 += z * z;
      ++n;
      EXPECT_GT(o.errors.iono_l1_m, 0.0);
      EXPECT_LT(o.errors.iono_l1_m, 30.0);
      if (o.elevation_rad > 70 * kDeg) {
        hi_cn0 += o.cn0_l1_dbhz;
        ++nh;
      }
      if (o.elevation_rad < 20 * kDeg) {
        lo_cn0 += o.cn0_l1_dbhz;
        ++nl;
      }
      EXPECT_GT(o.errors.sigma_code_l1_m, 0.2);
      EXPECT_LT(o.errors.sigma_code_l1_m, 3.0);
    }
  ASSERT_GT(nh, 0u);
  ASSERT_GT(nl, 0u);
  EXPECT_NEAR(chi2 / static_cast<double>(n), 1.0, 5.0 * std::sqrt(2.0 / static_cast<double>(n)));
  EXPECT_GT(hi_cn0 / static_cast<double>(nh), lo_cn0 / static_cast<double>(nl) + 5.0);
}

// Dual frequency: the geometry-free code combination carries (gamma - 1)
// times the L1 ionosphere plus the (gamma - 1) T_GD of the broadcast clock
// for L2 (IS-GPS-200N 20.3.3.3.3.2), multipath and noise.
TEST(ObservationSimulator, DualFrequencyCodesDifferByTheIonosphereAndGroupDelay) {
  MissionScenario sc = shortScenario(0.5);
  sc.receiver.dual_frequency = true;
  MissionSimulator sim(sc);
  const SimRun r = simulate(sim);
  const ObsTypeList& tl = sim.observationTypes();
  const int c1 = tl.find(ObsCode('C', '1', 'C')), c2 = tl.find(ObsCode('C', '2', 'W'));
  ASSERT_GE(c2, 0);
  ASSERT_GE(tl.find(ObsCode('L', '2', 'W')), 0);
  const double g1 = gps::kGammaL1L2 - 1.0;
  double worst = 0.0;
  for (std::size_t k = 0; k < r.epochs.size(); ++k)
    for (std::size_t i = 0; i < r.epochs[k].size(); ++i) {
      const SimulatedObservation& o = r.truth[k].observations[i];
      SatelliteState st;
      ASSERT_EQ(sim.gpsStore().evaluate(o.sat, o.t_tx, st), EphemerisStatus::kOk);
      const double want = g1 * o.errors.iono_l1_m + kC * g1 * st.tgd_s + o.errors.multipath_l2_m - o.errors.multipath_l1_m +
                          o.errors.code_noise_l2_m - o.errors.code_noise_l1_m;
      worst = std::max(worst, std::abs(r.epochs[k].at(i, c2).value - r.epochs[k].at(i, c1).value - want));
    }
  EXPECT_LT(worst, 2e-3);
}

// Doppler: the mean of two consecutive D1C equals minus the change of the
// noiseless pseudorange over the interval divided by lambda (to the
// curvature term rho''' h^2 / 12 ~ 0.03 m/s for a LEO at h = 10 s).
TEST(ObservationSimulator, DopplerIsTheRateOfThePseudorange) {
  MissionScenario sc = shortScenario(0.5);
  noiseless(sc.receiver);
  sc.receiver.clock.steering = ClockSteering::kFreeRunning;
  // A deterministic oscillator (initial bias and drift only): with the TCXO's
  // random-walk frequency noise the Doppler (instantaneous frequency) and the
  // code difference over 10 s (the mean frequency) differ by
  // c sqrt(S_b / dt + S_f dt / 12) = 0.17 m/s RMS, which is the clock model,
  // not the geometry this test checks.
  sc.receiver.clock.h0 = 0.0;
  sc.receiver.clock.h_minus2 = 0.0;
  // 1 s epochs: the mean of the end-point Dopplers differs from the code's
  // difference quotient by h^2 rho''' / 12, ~0.1 m/s at h = 10 s for a LEO
  // (rho''' ~ 1e-2 m/s^3), ~1e-3 m/s at 1 s.
  sc.receiver.interval_s = 1.0;
  MissionSimulator sim(sc);
  const SimRun r = simulate(sim);
  const int c1 = 0, d1 = sim.observationTypes().find(ObsCode('D', '1', 'C'));
  ASSERT_GE(d1, 0);
  double worst = 0.0;
  std::size_t compared = 0;
  for (std::size_t k = 1; k < r.epochs.size(); ++k)
    for (std::size_t i = 0; i < r.epochs[k].size(); ++i)
      for (std::size_t j = 0; j < r.epochs[k - 1].size(); ++j) {
        if (!(r.epochs[k - 1].satellites[j] == r.epochs[k].satellites[i])) continue;
        const double dt = (r.epochs[k].t - r.epochs[k - 1].t).toSeconds();
        const double rate = (r.epochs[k].at(i, c1).value - r.epochs[k - 1].at(j, c1).value) / dt;
        const double mean_d = 0.5 * (r.epochs[k].at(i, d1).value + r.epochs[k - 1].at(j, d1).value);
        worst = std::max(worst, std::abs(-rate / gps::kWavelengthL1 - mean_d) * gps::kWavelengthL1);
        ++compared;
      }
  ASSERT_GT(compared, 500u);
  EXPECT_LT(worst, 0.05);  // [m/s]
}

TEST(ObservationSimulator, SameSeedSameObservationsOtherSeedOthers) {
  auto values = [](std::uint64_t seed) {
    MissionScenario sc = shortScenario(0.25);
    sc.seed = seed;
    MissionSimulator sim(sc);
    std::vector<double> v;
    sim.run([&](const ObservationEpoch& e, const EpochTruth&) {
      for (const ObsValue& x : e.values) v.push_back(x.value);
    });
    return v;
  };
  const auto a = values(5), b = values(5), c = values(6);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) ASSERT_EQ(a[i], b[i]) << i;
  EXPECT_NE(a, c);
}

TEST(ObservationSimulator, RejectsBadModels) {
  MissionScenario sc = shortScenario(0.1);
  MissionSimulator sim(sc);
  sim.run([](const ObservationEpoch&, const EpochTruth&) {});
  ReceiverModel rx;
  rx.channels = 0;
  EXPECT_THROW(ObservationSimulator(sim.truth(), sim.gpsStore(), rx, 1), Error);
  rx = ReceiverModel{};
  rx.on_windows = {{sc.start + Duration::minutes(5), sc.start}};
  EXPECT_THROW(ObservationSimulator(sim.truth(), sim.gpsStore(), rx, 1), Error);
  ObservationSimulator ok(sim.truth(), sim.gpsStore(), ReceiverModel{}, 1);
  EXPECT_THROW(ok.run(sc.start, sc.start + Duration::hours(1), [](const ObservationEpoch&, const EpochTruth&) {}), Error);
}

TEST(ObservationSimulator, SignalModelFigures) {
  const SignalModel m;
  // C/N0 at zenith at the reference range and 12 dB lower at the horizon.
  EXPECT_NEAR(carrierToNoise(m, std::numbers::pi / 2, m.ref_range_m), 47.0, 1e-12);
  EXPECT_NEAR(carrierToNoise(m, 0.0, m.ref_range_m), 35.0, 1e-12);
  EXPECT_NEAR(carrierToNoise(m, std::numbers::pi / 2, 2.0 * m.ref_range_m), 47.0 - 6.0206, 1e-3);
  // DLL: 45 dB-Hz, B_L 0.5 Hz, D 0.5, T 20 ms: 1.99e-3 chips = 0.58 m (C/A).
  EXPECT_NEAR(dllNoiseM(m, 45.0, kC / 1.023e6), 0.584, 0.005);
  // PLL: 45 dB-Hz, 15 Hz: 0.0218 rad = 0.66 mm on L1.
  EXPECT_NEAR(pllNoiseM(m, 45.0, gps::kWavelengthL1) * 1e3, 0.66, 0.01);
  EXPECT_EQ(signalStrengthIndicator(44.0), 7);
  EXPECT_EQ(signalStrengthIndicator(30.0), 5);
  EXPECT_EQ(signalStrengthIndicator(5.0), 1);
  EXPECT_EQ(signalStrengthIndicator(60.0), 9);
  EXPECT_NEAR(multipathSigmaM(MultipathModel{}, 15 * kDeg), std::exp(-1.0), 1e-9);
}

}  // namespace
}  // namespace ogns::sim
