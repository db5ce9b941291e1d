#include "core/sim/observation_simulator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "core/error.h"
#include "core/frames/geodetic.h"
#include "core/frames/sagnac.h"
#include "core/gnss/gps_constants.h"
#include "core/sim/leo_ionosphere.h"

namespace ogns::sim {
namespace {

constexpr double kC = gps::kSpeedOfLight;
constexpr double kLambda1 = gps::kWavelengthL1;
constexpr double kLambda2 = gps::kWavelengthL2;
constexpr double kGamma = gps::kGammaL1L2;
// Code chip lengths [m]: C/A 1.023 Mchip/s, P 10.23 Mchip/s (IS-GPS-200N 3.3.2).
constexpr double kChipCa = kC / 1.023e6;
constexpr double kChipP = kC / 10.23e6;
constexpr double kMillisecond = 1e-3;

double roundTo(double v, double resolution) { return std::round(v / resolution) * resolution; }

// The two-state receiver clock (receiver_model.h).
class ReceiverClock {
 public:
  ReceiverClock(const ReceiverClockModel& m, SimRandom rng) : m_(m), rng_(rng) {
    b_ = rng_.uniform(-m.initial_bias_max_s, m.initial_bias_max_s);
    f_ = rng_.normal(m.initial_drift_sigma);
  }
  // One receiver interval dt (receiver time). The true time between the
  // two epochs is dt - (b_new - b_old), so b_new - b_old = (f dt + w) / (1 + f).
  bool step(double dt) {
    const double sb = m_.sb(), sf = m_.sf();
    const double q11 = sb * dt + sf * dt * dt * dt / 3.0, q12 = sf * dt * dt / 2.0, q22 = sf * dt;
    const double l11 = std::sqrt(q11);
    const double l21 = l11 > 0.0 ? q12 / l11 : 0.0;
    const double l22 = std::sqrt(std::max(0.0, q22 - l21 * l21));
    const double n1 = rng_.normal(), n2 = rng_.normal();
    const double w_b = l11 * n1, w_f = l21 * n1 + l22 * n2;
    b_ += (f_ * dt + w_b) / (1.0 + f_);
    f_ += w_f;
    if (m_.steering == ClockSteering::kMillisecondJumps && std::abs(b_) > 0.5 * kMillisecond) {
      b_ -= std::round(b_ / kMillisecond) * kMillisecond;
      return true;
    }
    return false;
  }
  double bias() const { return b_; }
  double drift() const { return f_; }

 private:
  ReceiverClockModel m_;
  SimRandom rng_;
  double b_ = 0.0, f_ = 0.0;
};

}  // namespace

const char* clockSteeringName(ClockSteering s) {
  switch (s) {
    case ClockSteering::kFreeRunning: return "free";
    case ClockSteering::kMillisecondJumps: return "ms-jumps";
  }
  return "?";
}

double ReceiverClockModel::sb() const { return 0.5 * h0; }
double ReceiverClockModel::sf() const { return 2.0 * std::numbers::pi * std::numbers::pi * h_minus2; }

ReceiverClockModel tcxoClock() {
  ReceiverClockModel m;
  m.name = "TCXO";
  m.h0 = 2e-19;
  m.h_minus2 = 2e-20;
  m.initial_bias_max_s = 0.5e-3;
  m.initial_drift_sigma = 1e-7;
  m.source = "Brown & Hwang 2012, table of Allan-variance coefficients: temperature-compensated crystal";
  return m;
}

ReceiverClockModel ocxoClock() {
  ReceiverClockModel m;
  m.name = "OCXO";
  m.h0 = 8e-20;
  m.h_minus2 = 4e-23;
  m.initial_bias_max_s = 0.5e-3;
  m.initial_drift_sigma = 1e-9;
  m.source = "Brown & Hwang 2012, table of Allan-variance coefficients: oven-controlled crystal";
  return m;
}

double carrierToNoise(const SignalModel& m, double elevation_rad, double range_m) {
  return m.cn0_zenith_dbhz + (m.cn0_horizon_dbhz - m.cn0_zenith_dbhz) * (1.0 - std::sin(elevation_rad)) -
         20.0 * std::log10(range_m / m.ref_range_m);
}

double dllNoiseM(const SignalModel& m, double cn0_dbhz, double chip_m) {
  const double c = std::pow(10.0, cn0_dbhz / 10.0);
  const double d = m.correlator_spacing_chips, t = m.predetection_s;
  return chip_m * std::sqrt(m.dll_bandwidth_hz / (2.0 * c) * d * (1.0 + 2.0 / (t * (2.0 - d) * c)));
}

double pllNoiseM(const SignalModel& m, double cn0_dbhz, double wavelength_m) {
  const double c = std::pow(10.0, cn0_dbhz / 10.0);
  return wavelength_m / (2.0 * std::numbers::pi) *
         std::sqrt(m.pll_bandwidth_hz / c * (1.0 + 1.0 / (2.0 * m.predetection_s * c)));
}

double multipathSigmaM(const MultipathModel& m, double elevation_rad) {
  return m.sigma0_m * std::exp(-std::max(0.0, elevation_rad) / m.e0_rad);
}

int signalStrengthIndicator(double cn0_dbhz) {
  const int k = static_cast<int>(std::floor(cn0_dbhz / 6.0));
  return std::clamp(k, 1, 9);
}

// Per GPS satellite: tracking state and its random processes.
struct ObservationSimulator::SatState {
  SatelliteId sat{};
  bool tracked = false;
  std::int64_t n1 = 0, n2 = 0;  // ambiguities [cycles]
  GaussMarkov mp1, mp2, sis;
  SimRandom code1, code2, phase1, phase2, doppler, ambiguity, slip;
  SatState(const SatelliteId& s, std::uint64_t seed, const ReceiverModel& rx)
      : sat(s),
        mp1(rx.multipath.tau_s, SimRandom(seed, SimStream::kMultipath, idx(s))),
        mp2(rx.multipath.tau_s, SimRandom(seed, SimStream::kMultipathL2, idx(s))),
        sis(rx.signal_in_space.tau_s, SimRandom(seed, SimStream::kSignalInSpace, idx(s))),
        code1(seed, SimStream::kCodeNoise, idx(s)),
        code2(seed, SimStream::kCodeNoiseL2, idx(s)),
        phase1(seed, SimStream::kPhaseNoise, idx(s)),
        phase2(seed, SimStream::kPhaseNoiseL2, idx(s)),
        doppler(seed, SimStream::kDopplerNoise, idx(s)),
        ambiguity(seed, SimStream::kAmbiguity, idx(s)),
        slip(seed, SimStream::kCycleSlip, idx(s)) {}
  static std::uint64_t idx(const SatelliteId& s) { return static_cast<std::uint64_t>(s.index()); }
};

// One satellite seen from the antenna at one reception time.
struct ObservationSimulator::Geometry {
  SatelliteState st{};      // at t_tx (ECEF axes of t_tx)
  Eigen::Vector3d r_sat = Eigen::Vector3d::Zero();  // at t_tx, axes of t_rx
  double tau_s = 0.0;       // flight time
  double range_m = 0.0;
  EphemerisStatus status = EphemerisStatus::kNoData;
};

ObservationSimulator::ObservationSimulator(const TruthOrbit& truth, const EphemerisSource& gps, const ReceiverModel& rx,
                                           std::uint64_t seed)
    : truth_(truth), gps_(gps), rx_(rx), seed_(seed) {
  auto bad = [](const char* field, const std::string& expected, const std::string& got) {
    throw Error(ErrorCode::kInvalidArgument, std::string("receiver model: bad ") + field,
                {.field = field, .expected = expected, .got = got});
  };
  if (!(rx_.interval_s > 0.0)) bad("interval_s", "> 0 s", std::to_string(rx_.interval_s));
  if (rx_.channels < 1) bad("channels", ">= 1", std::to_string(rx_.channels));
  if (!(rx_.elevation_mask_rad >= -std::numbers::pi / 2 && rx_.elevation_mask_rad < std::numbers::pi / 2))
    bad("elevation_mask", "-90 .. 90 deg", std::to_string(rx_.elevation_mask_rad * 180.0 / std::numbers::pi));
  if (!(rx_.ttff_s >= 0.0)) bad("ttff_s", ">= 0 s", std::to_string(rx_.ttff_s));
  for (std::size_t i = 0; i < rx_.on_windows.size(); ++i) {
    if (!(rx_.on_windows[i].off > rx_.on_windows[i].on)) bad("on_windows", "off after on", rx_.on_windows[i].on.toIso8601(0));
    if (i > 0 && rx_.on_windows[i].on < rx_.on_windows[i - 1].off)
      bad("on_windows", "sorted, not overlapping", rx_.on_windows[i].on.toIso8601(0));
  }
  if (rx_.clock.h0 < 0.0 || rx_.clock.h_minus2 < 0.0) bad("clock", "h0, h-2 >= 0", "negative");

  types_.system = GnssSystem::kGps;
  auto add = [&](const char* code) {
    ObsCode c;
    ObsCode::parse(code, &c);
    types_.codes.push_back(c);
    types_.file_codes.emplace_back(code);
    types_.scale.push_back(1.0);
    return static_cast<int>(types_.codes.size()) - 1;
  };
  slots_.c1c = add("C1C");
  slots_.l1c = add("L1C");
  if (rx_.doppler) slots_.d1c = add("D1C");
  slots_.s1c = add("S1C");
  if (rx_.dual_frequency) {
    slots_.c2w = add("C2W");
    slots_.l2w = add("L2W");
    slots_.s2w = add("S2W");
  }
  for (const SatelliteId& s : gps_.satellites())
    if (s.system == GnssSystem::kGps) sats_.push_back(s);
}

Eigen::Vector3d ObservationSimulator::antennaAt(const Instant& t_rx) const {
  const StateItrf s = truth_.itrfAt(t_rx);
  return s.r_m + rx_.antenna_offset_up_m * s.r_m.normalized();
}

bool ObservationSimulator::lightTime(const SatelliteId& sat, const Instant& t_rx, const Eigen::Vector3d& r_ant, double tau0,
                                     Geometry& g) const {
  double tau = tau0;
  for (int it = 0; it < 8; ++it) {
    g.status = gps_.evaluate(sat, t_rx - Duration::seconds(tau), g.st);
    if (g.status != EphemerisStatus::kOk) return false;
    g.r_sat = rotateForSignalFlight(g.st.r_itrf_m, tau, gps::kOmegaEarth);
    const double tau_new = (g.r_sat - r_ant).norm() / kC;
    const double d = std::abs(tau_new - tau);
    tau = tau_new;
    if (d < 1e-14) break;
  }
  // Final evaluation at the converged flight time.
  g.status = gps_.evaluate(sat, t_rx - Duration::seconds(tau), g.st);
  if (g.status != EphemerisStatus::kOk) return false;
  g.r_sat = rotateForSignalFlight(g.st.r_itrf_m, tau, gps::kOmegaEarth);
  g.tau_s = tau;
  g.range_m = (g.r_sat - r_ant).norm();
  return true;
}

void ObservationSimulator::run(const Instant& start, const Instant& stop, const Sink& sink,
                               const std::function<void(double)>& progress) {
  if (stop < start) {
    throw Error(ErrorCode::kInvalidArgument, "observation span: stop before start",
                {.field = "stop", .expected = ">= " + start.toIso8601(0), .got = stop.toIso8601(0)});
  }
  // The clock offset moves reception times by up to ~1 s for a free-running
  // clock over days; the truth must cover them.
  if (start - Duration::seconds(1.0) < truth_.begin() || stop + Duration::seconds(1.0) > truth_.end()) {
    throw Error(ErrorCode::kOutOfRange, "the simulated orbit does not cover the observation span (+/- 1 s)",
                {.field = "span", .expected = truth_.begin().toIso8601(0) + " .. " + truth_.end().toIso8601(0),
                 .got = start.toIso8601(0) + " .. " + stop.toIso8601(0)});
  }
  stats_ = {};
  clock_.clear();
  std::vector<SatState> state;
  state.reserve(sats_.size());
  for (const SatelliteId& s : sats_) state.emplace_back(s, seed_, rx_);
  ReceiverClock clock(rx_.clock, SimRandom(seed_, SimStream::kReceiverClock, 0));

  const auto n_epochs = static_cast<std::int64_t>(std::floor((stop - start).toSeconds() / rx_.interval_s + 1e-9)) + 1;
  clock_.reserve(static_cast<std::size_t>(n_epochs));
  ObservationEpoch epoch;
  EpochTruth truth;
  const int stride = static_cast<int>(types_.codes.size());
  const double mask = rx_.elevation_mask_rad;
  const double earth_r = kWgs84A + rx_.earth_clearance_m;
  bool was_usable = rx_.on_windows.empty();  // receiver tracking at the previous epoch
  std::size_t window = 0;
  double sum_sats = 0.0;
  const std::int64_t report_every = std::max<std::int64_t>(1, n_epochs / 100);

  struct Candidate {
    std::size_t k;
    Geometry g;
    double elevation, azimuth, cn0;
  };
  std::vector<Candidate> cand;
  std::vector<char> visible(state.size(), 0);
  std::vector<std::size_t> chosen;

  for (std::int64_t ke = 0; ke < n_epochs; ++ke) {
    ++stats_.epochs;
    const Instant t_tag = start + Duration::seconds(rx_.interval_s * static_cast<double>(ke));
    bool jumped = false;
    if (ke > 0) jumped = clock.step(rx_.interval_s);
    if (jumped) ++stats_.clock_jumps;
    const double b = clock.bias();
    stats_.max_abs_clock_bias_s = std::max(stats_.max_abs_clock_bias_s, std::abs(b));
    const Instant t_rx = t_tag - Duration::seconds(b);
    clock_.push_back({t_rx, b, clock.drift()});
    for (auto& s : state) {
      s.mp1.step(rx_.interval_s);
      s.mp2.step(rx_.interval_s);
      s.sis.step(rx_.interval_s);
    }
    if (progress && (ke % report_every == 0 || ke + 1 == n_epochs))
      progress(static_cast<double>(ke + 1) / static_cast<double>(n_epochs));

    // --- receiver power and TTFF ------------------------------------------
    bool usable = true;
    if (!rx_.on_windows.empty()) {
      while (window < rx_.on_windows.size() && rx_.on_windows[window].off < t_rx) ++window;
      const bool on = window < rx_.on_windows.size() && !(t_rx < rx_.on_windows[window].on);
      if (!on) {
        ++stats_.epochs_off;
        usable = false;
      } else if (t_rx < rx_.on_windows[window].on + Duration::seconds(rx_.ttff_s)) {
        ++stats_.epochs_ttff;
        usable = false;
      }
    }
    if (!usable) {
      if (was_usable)
        for (auto& s : state) s.tracked = false;  // switched off: every arc ends
      was_usable = false;
      continue;
    }
    was_usable = true;

    // --- geometry of every satellite -------------------------------------
    const StateItrf rx_state = truth_.itrfAt(t_rx);
    const Eigen::Vector3d up = rx_state.r_m.normalized();
    const Eigen::Vector3d r_ant = rx_state.r_m + rx_.antenna_offset_up_m * up;
    const Eigen::Vector3d east = Eigen::Vector3d::UnitZ().cross(up).normalized();
    const Eigen::Vector3d north = up.cross(east);
    const LeoIonoShell shell = leoIonoShell(rx_.ionosphere, r_ant);
    cand.clear();
    std::fill(visible.begin(), visible.end(), 0);
    for (std::size_t k = 0; k < state.size(); ++k) {
      Geometry g;
      if (!lightTime(state[k].sat, t_rx, r_ant, 0.075, g)) {
        ++stats_.no_ephemeris;
        continue;
      }
      const Eigen::Vector3d d = g.r_sat - r_ant;
      const Eigen::Vector3d los = d / g.range_m;
      const double elev = std::asin(std::clamp(los.dot(up), -1.0, 1.0));
      if (elev < mask) {
        ++stats_.below_mask;
        continue;
      }
      // Closest approach of the segment antenna -> satellite to the geocentre.
      const double s_min = std::clamp(-r_ant.dot(d) / d.squaredNorm(), 0.0, 1.0);
      if ((r_ant + s_min * d).norm() < earth_r) {
        ++stats_.earth_blocked;
        continue;
      }
      const double cn0 = carrierToNoise(rx_.signal, elev, g.range_m);
      if (cn0 < rx_.signal.tracking_threshold_dbhz) {
        ++stats_.weak_signal;
        continue;
      }
      const double az = std::atan2(los.dot(east), los.dot(north));
      visible[k] = 1;
      cand.push_back({k, g, elev, az < 0.0 ? az + 2.0 * std::numbers::pi : az, cn0});
    }
    // --- channels: keep the tracked, then the highest new ones -----------
    for (std::size_t k = 0; k < state.size(); ++k)
      if (!visible[k]) state[k].tracked = false;
    chosen.clear();
    int busy = 0;
    for (std::size_t i = 0; i < cand.size(); ++i)
      if (state[cand[i].k].tracked) {
        chosen.push_back(i);
        ++busy;
      }
    std::vector<std::size_t> fresh;
    for (std::size_t i = 0; i < cand.size(); ++i)
      if (!state[cand[i].k].tracked) fresh.push_back(i);
    std::stable_sort(fresh.begin(), fresh.end(),
                     [&](std::size_t a, std::size_t b2) { return cand[a].elevation > cand[b2].elevation; });
    for (std::size_t i : fresh) {
      if (busy >= rx_.channels) {
        ++stats_.no_channel;
        continue;
      }
      chosen.push_back(i);
      ++busy;
    }
    std::sort(chosen.begin(), chosen.end(),
              [&](std::size_t a, std::size_t b2) { return state[cand[a].k].sat < state[cand[b2].k].sat; });
    if (chosen.empty()) {
      ++stats_.epochs_empty;
      continue;
    }

    // --- observables ------------------------------------------------------
    epoch.reset(stride);
    epoch.t = t_tag;
    epoch.flag = kEpochOk;
    truth.t_tag = t_tag;
    truth.t_rx = t_rx;
    truth.clock_bias_s = b;
    truth.clock_drift_sps = clock.drift();
    truth.clock_jump = jumped;
    truth.r_antenna_itrf_m = r_ant;
    truth.observations.clear();
    for (std::size_t i : chosen) {
      Candidate& c = cand[i];
      SatState& s = state[c.k];
      SimulatedObservation o;
      o.sat = s.sat;
      o.elevation_rad = c.elevation;
      o.azimuth_rad = c.azimuth;
      o.cn0_l1_dbhz = c.cn0;
      o.geometric_range_m = c.g.range_m;
      o.t_tx = t_rx - Duration::seconds(c.g.tau_s);
      o.r_sat_m = c.g.r_sat;
      if (!s.tracked) {
        // New arc: new integer ambiguities (phase ~ code / lambda + N).
        s.tracked = true;
        s.n1 = s.ambiguity.uniformInt(-1'000'000, 1'000'000);
        s.n2 = s.ambiguity.uniformInt(-1'000'000, 1'000'000);
        o.new_arc = true;
        ++stats_.arcs;
      } else if (rx_.cycle_slip_probability > 0.0 && s.slip.uniform() < rx_.cycle_slip_probability) {
        std::int64_t j1 = s.slip.uniformInt(-20, 19), j2 = s.slip.uniformInt(-20, 19);
        if (j1 >= 0) ++j1;  // never 0
        if (j2 >= 0) ++j2;
        s.n1 += j1;
        s.n2 += j2;
        o.cycle_slip = true;
        ++stats_.cycle_slips;
      }
      const SatelliteState& st = c.g.st;
      const double dts_l1 = st.clockFor(GpsSignal::kL1CA);
      const double dts_l2 = st.clockFor(GpsSignal::kL2P);
      const double dts_if = st.clockFor(GpsSignal::kIonoFreeL1L2);
      o.sat_clock_l1_s = dts_l1;
      InjectedErrors& e = o.errors;
      const Eigen::Vector3d los = (c.g.r_sat - r_ant) / c.g.range_m;
      if (rx_.ionosphere.enabled)
        e.iono_l1_m = leoIonosphereDelay(rx_.ionosphere, shell, r_ant, los, c.elevation, t_rx).delay_l1_m;
      e.signal_in_space_m = rx_.signal_in_space.sigma_m * s.sis.value();
      e.sigma_multipath_m = multipathSigmaM(rx_.multipath, c.elevation);
      e.multipath_l1_m = e.sigma_multipath_m * s.mp1.value();
      e.multipath_l2_m = e.sigma_multipath_m * s.mp2.value();
      e.sigma_code_l1_m = rx_.code_noise_scale * dllNoiseM(rx_.signal, c.cn0, kChipCa);
      e.code_noise_l1_m = e.sigma_code_l1_m * s.code1.normal();
      e.sigma_phase_l1_m = rx_.phase_noise_scale * pllNoiseM(rx_.signal, c.cn0, kLambda1);
      e.phase_noise_l1_m = e.sigma_phase_l1_m * s.phase1.normal();

      const double rho = c.g.range_m;
      const double common = rho + kC * b + e.signal_in_space_m;
      const std::size_t row = epoch.addSatellite(s.sat);
      const int ssi1 = signalStrengthIndicator(c.cn0);
      const auto lli_phase = static_cast<std::uint8_t>(o.new_arc || o.cycle_slip ? 1 : 0);
      {
        ObsValue& v = epoch.at(row, slots_.c1c);
        v.value = roundTo(common - kC * dts_l1 + e.iono_l1_m + e.multipath_l1_m + e.code_noise_l1_m, 1e-3);
        v.ssi = static_cast<std::uint8_t>(ssi1);
      }
      {
        ObsValue& v = epoch.at(row, slots_.l1c);
        const double l1_m = common - kC * dts_if - e.iono_l1_m + e.phase_noise_l1_m;
        v.value = roundTo(l1_m / kLambda1 + static_cast<double>(s.n1), 1e-3);
        v.ssi = static_cast<std::uint8_t>(ssi1);
        v.lli = lli_phase;
      }
      if (slots_.d1c >= 0) {
        // Range rate by a central difference of the light-time solution over
        // +/- 0.5 s (truncation ~1e-4 m/s), clock rates from the models.
        constexpr double kHalf = 0.5;
        Geometry ga, gb;
        const Instant ta = t_rx - Duration::seconds(kHalf), tb = t_rx + Duration::seconds(kHalf);
        double rate = 0.0;
        if (lightTime(s.sat, ta, antennaAt(ta), c.g.tau_s, ga) && lightTime(s.sat, tb, antennaAt(tb), c.g.tau_s, gb)) {
          rate = (gb.range_m - ga.range_m) / (2.0 * kHalf);
        }
        const double dts_rate = st.clock_drift_sps + st.relativity_rate_sps;
        const double sigma_d = rx_.signal.doppler_sigma_hz_45 * std::pow(10.0, (45.0 - c.cn0) / 20.0);
        e.doppler_noise_hz = rx_.phase_noise_scale * sigma_d * s.doppler.normal();
        ObsValue& v = epoch.at(row, slots_.d1c);
        v.value = roundTo(-(rate + kC * (clock.drift() - dts_rate)) / kLambda1 + e.doppler_noise_hz, 1e-3);
        v.ssi = static_cast<std::uint8_t>(ssi1);
      }
      {
        ObsValue& v = epoch.at(row, slots_.s1c);
        v.value = roundTo(c.cn0, 1e-3);
      }
      if (rx_.dual_frequency) {
        const double cn0_2 = c.cn0 - rx_.signal.l2_cn0_loss_db;
        const int ssi2 = signalStrengthIndicator(cn0_2);
        e.sigma_code_l2_m = rx_.code_noise_scale * dllNoiseM(rx_.signal, cn0_2, kChipP);
        e.code_noise_l2_m = e.sigma_code_l2_m * s.code2.normal();
        e.phase_noise_l2_m = rx_.phase_noise_scale * pllNoiseM(rx_.signal, cn0_2, kLambda2) * s.phase2.normal();
        {
          ObsValue& v = epoch.at(row, slots_.c2w);
          v.value = roundTo(common - kC * dts_l2 + kGamma * e.iono_l1_m + e.multipath_l2_m + e.code_noise_l2_m, 1e-3);
          v.ssi = static_cast<std::uint8_t>(ssi2);
        }
        {
          ObsValue& v = epoch.at(row, slots_.l2w);
          const double l2_m = common - kC * dts_if - kGamma * e.iono_l1_m + e.phase_noise_l2_m;
          v.value = roundTo(l2_m / kLambda2 + static_cast<double>(s.n2), 1e-3);
          v.ssi = static_cast<std::uint8_t>(ssi2);
          v.lli = lli_phase;
        }
        {
          ObsValue& v = epoch.at(row, slots_.s2w);
          v.value = roundTo(cn0_2, 1e-3);
        }
      }
      truth.observations.push_back(o);
    }
    const int n = static_cast<int>(epoch.size());
    if (stats_.epochs_written == 0) {
      stats_.min_satellites = n;
      stats_.max_satellites = n;
    }
    stats_.min_satellites = std::min(stats_.min_satellites, n);
    stats_.max_satellites = std::max(stats_.max_satellites, n);
    sum_sats += n;
    ++stats_.epochs_written;
    stats_.observations += n;
    sink(epoch, truth);
  }
  stats_.mean_satellites = stats_.epochs_written > 0 ? sum_sats / static_cast<double>(stats_.epochs_written) : 0.0;
}

}  // namespace ogns::sim
