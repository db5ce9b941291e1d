#pragma once
// A synthetic GPS-on-LEO scenario for the RDEKF unit tests: a truth orbit
// propagated by RK8(7) with a chosen force model, a 24-satellite Walker GPS
// constellation on circular orbits, and pseudoranges made exactly as the
// filter's measurement model assumes (light time iterated, receiver clock
// offset in the reception time, satellite positions at transmission in the
// ITRF axes of the receiver time tag), plus Gaussian noise of a known sigma.
// Everything is deterministic (fixed seed).

#include <Eigen/Core>
#include <cmath>
#include <random>
#include <vector>

#include "core/gnss/gps_constants.h"
#include "core/orbit/arc_frame.h"
#include "core/orbit/force_model.h"
#include "core/orbit/position_fit.h"
#include "core/orbit/rdekf.h"
#include "core/time/instant.h"

namespace ogns::orbit::test {

struct Scenario {
  ArcFrame frame;
  std::vector<double> taus;          // truth times [s], 1 s apart
  std::vector<StateEci> truth_eci;   // at taus
  double clock_b0_s = 1.0e-4;        // receiver clock offset at tau = 0 [s]
  double clock_f_sps = 2.0e-9;       // its rate [s/s]
  double noise_m = 1.0;

  double clockS(double tau) const { return clock_b0_s + clock_f_sps * tau; }
  StateItrf truthItrf(std::size_t i) const { return frame.toItrf(taus[i], truth_eci[i]); }
  std::size_t indexOf(double tau) const { return static_cast<std::size_t>(std::llround(tau - taus.front())); }

  // Circular GPS orbits, Walker 24/6/1-like: a = 26,560 km, i = 55 deg.
  static Eigen::Vector3d gpsEci(int k, double tau) {
    const double a = 26560e3, inc = 55.0 * M_PI / 180.0;
    const int plane = k / 4, slot = k % 4;
    const double raan = plane * M_PI / 3.0;
    const double n = std::sqrt(3.986004415e14 / (a * a * a));
    const double u = slot * M_PI / 2.0 + plane * M_PI / 12.0 + n * tau;
    const Eigen::Vector3d p(a * std::cos(u), a * std::sin(u) * std::cos(inc), a * std::sin(u) * std::sin(inc));
    return Eigen::Vector3d(std::cos(raan) * p.x() - std::sin(raan) * p.y(),
                           std::sin(raan) * p.x() + std::cos(raan) * p.y(), p.z());
  }

  // Truth LEO position in Eci at an arbitrary tau (Hermite between 1 s samples).
  Eigen::Vector3d leoEci(double tau) const {
    const double f = tau - taus.front();
    std::size_t i = static_cast<std::size_t>(std::floor(f));
    if (i + 1 >= taus.size()) i = taus.size() - 2;
    const double s = f - static_cast<double>(i);
    const StateEci& a = truth_eci[i];
    const StateEci& b = truth_eci[i + 1];
    const double h00 = 2 * s * s * s - 3 * s * s + 1, h10 = s * s * s - 2 * s * s + s, h01 = -2 * s * s * s + 3 * s * s,
                 h11 = s * s * s - s * s;
    return h00 * a.r_m + h10 * a.v_mps + h01 * b.r_m + h11 * b.v_mps;
  }

  // The measurement epoch with receiver time tag tau_tag (GPS time of the tag).
  MeasurementEpoch epoch(double tau_tag, std::mt19937_64& rng) const {
    std::normal_distribution<double> noise(0.0, noise_m);
    MeasurementEpoch e;
    e.t = frame.instant(tau_tag);
    const double tau_rx = tau_tag - clockS(tau_tag);  // true reception (GPS) time
    const Eigen::Vector3d r_rx = leoEci(tau_rx);
    const Eigen::Matrix3d m = frame.eciToItrf(tau_tag);
    for (int k = 0; k < 24; ++k) {
      double flight = 0.07;
      Eigen::Vector3d rs;
      for (int it = 0; it < 5; ++it) {
        rs = gpsEci(k, tau_rx - flight);
        flight = (rs - r_rx).norm() / gps::kSpeedOfLight;
      }
      // Visible: above -5 deg of the LEO horizon and not through the Earth.
      const Eigen::Vector3d d = rs - r_rx;
      if (d.normalized().dot(r_rx.normalized()) < std::sin(-5.0 * M_PI / 180.0)) continue;
      const double t_min = std::clamp(-r_rx.dot(d) / d.squaredNorm(), 0.0, 1.0);
      if ((r_rx + t_min * d).norm() < 6378e3 + 100e3) continue;
      PseudorangeObservation o;
      o.sat = SatelliteId{GnssSystem::kGps, k + 1};
      // rho' = c (t_tag - t_tx) = geometric range + c b.
      o.pseudorange_m = gps::kSpeedOfLight * (tau_tag - (tau_rx - flight)) + noise(rng);
      o.r_sat_itrf_m = m * rs;
      e.pseudoranges.push_back(o);
    }
    return e;
  }
};

// A GRACE-like truth over [0, span] at 1 s from a given force model.
inline Scenario makeScenario(const ForceModelConfig& truth_model, double span_s) {
  Scenario s;
  const Instant epoch = Instant::fromGpsWeekTow(1419, 3 * 86400.0);  // 2007-03-21
  s.frame = ArcFrame(epoch, EarthOrientation{});
  const ForceModel model(truth_model, s.frame);
  StateEci y0;
  y0.r_m = Eigen::Vector3d(1.2e6, -2.1e6, 6.36e6);
  y0.r_m *= (6378e3 + 470e3) / y0.r_m.norm();
  // Circular speed, near-polar.
  const Eigen::Vector3d h = Eigen::Vector3d(0.9, 0.4, -0.05).cross(y0.r_m).normalized();
  y0.v_mps = h.cross(y0.r_m).normalized() * std::sqrt(3.986004415e14 / y0.r_m.norm());
  for (double t = 0.0; t <= span_s + 1e-9; t += 1.0) s.taus.push_back(t);
  s.truth_eci = propagateToTimes(model, y0, 0.0, s.taus);
  return s;
}

}  // namespace ogns::orbit::test
