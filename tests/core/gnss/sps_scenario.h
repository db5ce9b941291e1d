#pragma once
// Synthetic GPS measurements with a known answer, for the SPS, RAIM and
// velocity tests: a 24-satellite broadcast constellation (IS-GPS-200 user
// algorithm evaluates it exactly as the solver will), a receiver on the
// ground or in a 470 km orbit, and C1/P1/P2/L1/L2/D1 generated from the
// exact geometry:
//   tau  = |Rz(omega tau) r_s(t_rx - tau) - r_rx| / c   (iterated to 1e-15 s)
//   code = c (tau + dt_r - b_s(signal)) + k I,   b_s = af0 + af1 dt + dt_rel - k_tgd T_GD
//   phase (m) = c (tau + dt_r - b_s,phase) - k I + lambda N
// with the receiver time tag t_rx + dt_r. No troposphere; ionosphere I only
// when asked. The orbit is propagated in inertial axes with two-body + J2
// (RK4, 1 s) and rotated into Earth-fixed axes with the Earth rate.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>
#include <map>
#include <vector>

#include "core/frames/geodetic.h"
#include "core/frames/sagnac.h"
#include "core/gnss/broadcast_ephemeris_store.h"
#include "core/gnss/gps_constants.h"
#include "core/gnss/gps_ephemeris.h"
#include "core/gnss/sps_measurement.h"
#include "core/orbit/zonal_gravity.h"

namespace ogns::test {

inline const Instant kScenarioT0 = Instant::fromGpsWeekTow(1419, 300000.0);

inline std::vector<GpsEphemeris> syntheticConstellation() {
  std::vector<GpsEphemeris> out;
  int prn = 1;
  for (int plane = 0; plane < 6; ++plane) {
    for (int slot = 0; slot < 4; ++slot, ++prn) {
      GpsEphemeris e;
      e.sat = {GnssSystem::kGps, prn};
      e.toe = e.toc = kScenarioT0;
      e.toe_sow = kScenarioT0.gpsWeekTow().tow;
      e.week = 1419;
      e.sqrt_a = 5153.7;
      e.e = 0.004 + 0.001 * slot;
      e.i0_rad = 0.96;
      e.omega0_rad = plane * M_PI / 3.0;
      e.omega_rad = 0.3 * slot;
      e.m0_rad = slot * M_PI / 2.0 + plane * 0.26;
      e.omega_dot_radps = -8e-9;
      e.af0_s = 1e-5 * ((prn % 7) - 3);
      e.af1_sps = 1e-12 * ((prn % 5) - 2);
      e.tgd_s = -4e-9 + 5e-10 * (prn % 4);
      e.iode = e.iodc = prn;
      e.fit_interval_h = 4.0;
      out.push_back(e);
    }
  }
  return out;
}

struct ReceiverState {
  Eigen::Vector3d r = Eigen::Vector3d::Zero();  // ITRF [m]
  Eigen::Vector3d v = Eigen::Vector3d::Zero();  // ITRF [m/s]
};

// A LEO in free fall (two-body + J2), ITRF states at t0 + k dt.
class LeoOrbit {
 public:
  explicit LeoOrbit(double duration_s, double inclination_rad = 1.56, double altitude_m = 470e3) {
    const double a = kWgs84A + altitude_m;
    const double v = std::sqrt(orbit::kGmEgm96 / a);
    Eigen::Vector3d r(a, 0.0, 0.0), vv(0.0, v * std::cos(inclination_rad), v * std::sin(inclination_rad));
    const orbit::TwoBodyJ2 grav;
    auto acc = [&](const Eigen::Vector3d& x) { return grav.acceleration(x); };
    const int n = static_cast<int>(duration_s) + 1;
    eci_.reserve(static_cast<std::size_t>(n));
    for (int k = 0; k < n; ++k) {
      eci_.push_back({r, vv});
      // RK4, 1 s
      const double h = 1.0;
      const Eigen::Vector3d k1v = acc(r), k1r = vv;
      const Eigen::Vector3d k2v = acc(r + 0.5 * h * k1r), k2r = vv + 0.5 * h * k1v;
      const Eigen::Vector3d k3v = acc(r + 0.5 * h * k2r), k3r = vv + 0.5 * h * k2v;
      const Eigen::Vector3d k4v = acc(r + h * k3r), k4r = vv + h * k3v;
      r += h / 6.0 * (k1r + 2 * k2r + 2 * k3r + k4r);
      vv += h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    }
  }
  // ITRF state at t0 + t_s (t_s not necessarily whole: Hermite between the 1 s nodes).
  ReceiverState at(double t_s) const {
    const int i = static_cast<int>(std::floor(t_s));
    const double f = t_s - i;
    const auto& a = eci_[static_cast<std::size_t>(i)];
    const auto& b = eci_[static_cast<std::size_t>(i + 1)];
    const double h00 = 2 * f * f * f - 3 * f * f + 1, h10 = f * f * f - 2 * f * f + f, h01 = -2 * f * f * f + 3 * f * f,
                 h11 = f * f * f - f * f;
    const Eigen::Vector3d r = h00 * a.r + h10 * a.v + h01 * b.r + h11 * b.v;
    const double g00 = 6 * f * f - 6 * f, g10 = 3 * f * f - 4 * f + 1, g01 = -6 * f * f + 6 * f, g11 = 3 * f * f - 2 * f;
    const Eigen::Vector3d v = g00 * a.r + g10 * a.v + g01 * b.r + g11 * b.v;  // per second (h = 1)
    // Passive Rz(omega t): inertial axes of t0 -> Earth-fixed axes of t0 + t_s.
    ReceiverState s;
    s.r = rotateForSignalFlight(r, t_s);
    const Eigen::Vector3d w(0, 0, gps::kOmegaEarth);
    s.v = rotateForSignalFlight(v, t_s) - w.cross(s.r);
    return s;
  }

 private:
  std::vector<ReceiverState> eci_;
};

struct SimOptions {
  double dt_r_s = 3e-4;     // receiver clock error [s]
  double tec_l1_m = 0.0;    // L1 ionospheric delay at zenith-equivalent [m] (same for all satellites)
  double ground_mask_rad = 0.0;  // ground receivers: satellites below are not tracked
  bool ground = true;
  std::map<int, double> code_bias_m;  // PRN -> bias added to every code (a fault)
  std::map<int, double> ambiguity_m;  // PRN -> phase ambiguity (default: a PRN-dependent value)
  double code_clock_jump_m = 0.0;     // added to every code only (receiver clock step seen by code)
  double phase_clock_jump_m = 0.0;    // added to every phase only
  int max_sats = 40;
};

// One epoch observed at true reception time t_rx by a receiver at `rx`
// (for moving receivers `orbit` gives the position at other times for the
// Doppler); its time tag is t_rx + dt_r.
inline SpsEpoch simulateEpoch(const std::vector<GpsEphemeris>& eph, const Instant& t_rx,
                              const std::function<ReceiverState(const Instant&)>& rx, const SimOptions& o) {
  constexpr double c = gps::kSpeedOfLight;
  const double g = gps::kGammaL1L2;
  SpsEpoch ep;
  ep.t_tag = t_rx + Duration::seconds(o.dt_r_s);
  const ReceiverState me = rx(t_rx);
  // Geometric range + satellite clock at a reception instant (for Doppler by differences).
  auto rangeAndClock = [&](const GpsEphemeris& e, const Instant& t, const Eigen::Vector3d& r_rx, double& tau,
                           double& clk, double& tgd, Eigen::Vector3d& r_sat) {
    tau = 0.07;
    for (int i = 0; i < 8; ++i) {
      const GpsOrbitState s = evaluateGpsOrbit(e, t - Duration::seconds(tau));
      tau = (rotateForSignalFlight(s.r_itrf_m, tau) - r_rx).norm() / c;
    }
    const Instant t_tx = t - Duration::seconds(tau);
    const GpsOrbitState s = evaluateGpsOrbit(e, t_tx);
    r_sat = rotateForSignalFlight(s.r_itrf_m, tau);
    clk = evaluateGpsClock(e, t_tx).bias_s + s.relativity_s;
    tgd = e.tgd_s;
  };
  for (const GpsEphemeris& e : eph) {
    double tau = 0, clk = 0, tgd = 0;
    Eigen::Vector3d rs;
    rangeAndClock(e, t_rx, me.r, tau, clk, tgd, rs);
    const Eigen::Vector3d los = (rs - me.r).normalized();
    if (o.ground) {
      const Eigen::Vector3d up = me.r.normalized();
      if (los.dot(up) < std::sin(o.ground_mask_rad)) continue;
    } else {
      // Earth blocking: the closest approach of the line of sight to the
      // Earth's centre must stay 100 km above the surface.
      const double t = -me.r.dot(los);
      const double d = t > 0 ? (me.r + t * los).norm() : me.r.norm();
      if (d < kWgs84A + 100e3) continue;
    }
    if (static_cast<int>(ep.sats.size()) >= o.max_sats) break;
    const double base = c * (tau + o.dt_r_s - clk);
    const double bias = o.code_bias_m.count(e.sat.prn) ? o.code_bias_m.at(e.sat.prn) : 0.0;
    const double amb = o.ambiguity_m.count(e.sat.prn) ? o.ambiguity_m.at(e.sat.prn) : 1000.0 + 37.0 * e.sat.prn;
    SpsSatelliteObs s;
    s.sat = e.sat;
    s.c1_m = base + c * tgd + o.tec_l1_m + bias + o.code_clock_jump_m;
    s.p1_m = s.c1_m;
    s.p2_m = base + c * g * tgd + g * o.tec_l1_m + bias + o.code_clock_jump_m;
    s.l1_cyc = (base - o.tec_l1_m + amb + o.phase_clock_jump_m) / gps::kWavelengthL1;
    s.l2_cyc = (base - g * o.tec_l1_m + 0.8 * amb + o.phase_clock_jump_m) / gps::kWavelengthL2;
    // Doppler from the range-plus-clock rate (central difference over 0.2 s).
    double tau_a, clk_a, tgd_a, tau_b, clk_b, tgd_b;
    Eigen::Vector3d rsa, rsb;
    const Instant ta = t_rx - Duration::seconds(0.1), tb = t_rx + Duration::seconds(0.1);
    rangeAndClock(e, ta, rx(ta).r, tau_a, clk_a, tgd_a, rsa);
    rangeAndClock(e, tb, rx(tb).r, tau_b, clk_b, tgd_b, rsb);
    const double rate = c * ((tau_b - clk_b) - (tau_a - clk_a)) / 0.2;
    s.d1_hz = -rate / gps::kWavelengthL1;
    s.s1 = 45.0;
    ep.sats.push_back(s);
  }
  return ep;
}

inline SpsAvailability allObservables() { return {true, true, true, true, true, true, true}; }

inline ReceiverState groundSite() {
  ReceiverState s;
  s.r = geodeticToItrf(Geodetic::fromDegrees(30.38, -97.73, 200.0));
  return s;
}

}  // namespace ogns::test
