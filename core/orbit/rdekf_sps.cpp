#include "core/orbit/rdekf_sps.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "core/error.h"
#include "core/gnss/gps_constants.h"
#include "core/gnss/velocity.h"

namespace ogns::orbit {

namespace {

constexpr double kTimeTolS = 1e-6;

bool validated(SpsQuality q) { return q == SpsQuality::kValidated || q == SpsQuality::kValidatedAfterExclusion; }

// First fix with t >= from (binary search; fixes are in time order).
std::vector<KinematicFix>::const_iterator firstFrom(const std::vector<KinematicFix>& f, const Instant& from) {
  return std::lower_bound(f.begin(), f.end(), from, [](const KinematicFix& k, const Instant& t) {
    return (k.t - t).toSeconds() < -kTimeTolS;
  });
}

// Thesis Algorithm 3.2's difference of two fixes, with the free-fall
// correction of the lag (core/gnss/velocity.h endpointVelocity).
InitialCondition fromPair(const KinematicFix& a, const KinematicFix& b, const InitialConditionSigmas& s) {
  InitialCondition ic = initialFromSps(a, b, s);
  const double dt = (b.t - a.t).toSeconds();
  ic.x.segment<3>(kIdxVel) = endpointVelocity(b.r_itrf_m - a.r_itrf_m, dt, a.r_itrf_m, b.r_itrf_m, true);
  ic.description += " (difference of fixes " + a.t.toIso8601(1) + " and " + b.t.toIso8601(1) +
                    ", free-fall corrected)";
  return ic;
}

}  // namespace

std::optional<KinematicFix> kinematicFixFromSps(const SpsSolution& s, const SpsFixOptions& o) {
  if (!s.has_position) return std::nullopt;
  if (o.require_validated && !validated(s.quality)) return std::nullopt;
  KinematicFix f;
  f.t = s.t_tag;
  f.r_itrf_m = s.r_itrf_m;
  f.clock_bias_m = s.clock_bias_m;
  f.satellites = s.used;
  f.pdop = s.dops.valid ? s.dops.pdop : 0.0;
  const bool phase_velocity =
      s.has_velocity && (s.velocity_method == VelocityMethod::kCarrierPhase || s.velocity_method == VelocityMethod::kDoppler);
  if (phase_velocity) {
    f.v_itrf_mps = s.v_itrf_mps;
    f.clock_drift_mps = s.clock_drift_mps;
  }
  if (o.to_filter_convention) {
    // r(t_tag) = r_rx + (v + w x r) b: the inverse of rdekf.h's receiver
    // position at GPS time t - b (only with a velocity: without one the shift,
    // |v| b, stays inside the fix's sigma for |b| < 1 us).
    if (f.v_itrf_mps) {
      const Eigen::Vector3d w(0.0, 0.0, gps::kOmegaEarth);
      const double b_s = s.clock_bias_m / gps::kSpeedOfLight;
      f.r_itrf_m += (*f.v_itrf_mps + w.cross(f.r_itrf_m)) * b_s;
    }
    f.r_itrf_m -= o.antenna_up_m * f.r_itrf_m.normalized();
  }
  return f;
}

SpsFixSeries computeSpsFixes(const std::vector<SpsEpoch>& epochs, const SpsAvailability& availability,
                             const EphemerisSource& ephemeris, const SpsFixOptions& options,
                             const std::function<bool(const Instant&)>& tracking) {
  SpsFixSeries out;
  SpsSolver solver(ephemeris, options.sps, availability);
  SpsSolution sol;
  bool was_tracking = true;
  std::int64_t with_velocity = 0;
  for (const SpsEpoch& e : epochs) {
    const bool on = !tracking || tracking(e.t_tag);
    if (!on) {
      was_tracking = false;
      continue;
    }
    // The receiver was off: it starts again from scratch (no arcs, smoothers
    // or a priori state survive an off period).
    if (!was_tracking) solver.reset();
    was_tracking = true;
    solver.solve(e, sol);
    if (e.sats.empty()) continue;
    ++out.epochs_solved;
    if (std::optional<KinematicFix> f = kinematicFixFromSps(sol, options)) {
      if (f->v_itrf_mps) ++with_velocity;
      out.fixes.push_back(*f);
    } else if (sol.has_position) {
      ++out.rejected_quality;
    }
  }
  out.stats = solver.stats();
  char buf[256];
  std::snprintf(buf, sizeof buf, "SPS %s %s, velocity %s: %zu fixes (%lld with velocity) of %lld epochs",
                spsModeName(options.sps.mode), spsObservableName(solver.observable()),
                solver.velocityMethod() == VelocityMethod::kCarrierPhase ? "carrier phase"
                : solver.velocityMethod() == VelocityMethod::kDoppler     ? "Doppler"
                                                                          : "none",
                out.fixes.size(), static_cast<long long>(with_velocity), static_cast<long long>(out.epochs_solved));
  out.description = buf;
  return out;
}

SpsFixSeries computeSpsFixes(const ObservationHeader& header, const std::vector<ObservationEpoch>& epochs,
                             const EphemerisSource& ephemeris, const SpsFixOptions& options,
                             const std::function<bool(const Instant&)>& tracking) {
  const SpsMeasurementExtractor extractor(header);
  std::vector<SpsEpoch> sps(epochs.size());
  for (std::size_t i = 0; i < epochs.size(); ++i) extractor.extract(epochs[i], sps[i]);
  return computeSpsFixes(sps, extractor.availability(), ephemeris, options, tracking);
}

InitialCondition initialFromSpsFixes(const SpsFixSeries& fixes, InitialConditionKind kind, const Instant& from,
                                     const Sgp4StateFunction& sgp4, const InitialConditionSigmas& sigmas,
                                     double max_pair_gap_s) {
  const std::vector<KinematicFix>& f = fixes.fixes;
  const auto none = [&](const std::string& what) {
    throw Error(ErrorCode::kUnprocessable,
                std::string("no SPS fix for the ") + initialConditionKindName(kind) + " initial condition: " + what +
                    " (" + fixes.description + "); try another --ic or a later --start",
                ErrorContext{"", 0, 0, "ic", what, std::to_string(f.size()) + " validated fixes"});
  };
  auto it = firstFrom(f, from);
  switch (kind) {
    case InitialConditionKind::kSps:
      for (; it != f.end() && std::next(it) != f.end(); ++it) {
        const double dt = (std::next(it)->t - it->t).toSeconds();
        if (dt > 0.0 && dt <= max_pair_gap_s) {
          InitialCondition ic = fromPair(*it, *std::next(it), sigmas);
          ic.description = fixes.description + "; " + ic.description;
          return ic;
        }
      }
      none("two consecutive validated fixes at most " + std::to_string(max_pair_gap_s) + " s apart");
      break;
    case InitialConditionKind::kSpsSgp4: {
      if (!sgp4) {
        throw Error(ErrorCode::kInvalidArgument, "the sps-sgp4 initial condition needs an SGP4 state (a TLE)",
                    ErrorContext{"", 0, 0, "tle", "a TLE", "none"});
      }
      for (; it != f.end(); ++it) {
        if (const std::optional<StateItrf> s = sgp4(it->t)) {
          InitialCondition ic = initialFromSpsAndSgp4(*it, *s, sigmas);
          ic.description = fixes.description + "; " + ic.description;
          return ic;
        }
      }
      none("a validated fix where SGP4 gives a state");
      break;
    }
    case InitialConditionKind::kSpsCarrierPhase:
      for (; it != f.end(); ++it) {
        if (it->v_itrf_mps) {
          InitialCondition ic = initialFromSpsAndCarrierPhase(*it, sigmas);
          ic.description = fixes.description + "; " + ic.description;
          return ic;
        }
      }
      none("a validated fix with a carrier-phase velocity (needs the phase at two consecutive epochs)");
      break;
    default:
      break;
  }
  throw Error(ErrorCode::kInvalidArgument, "initialFromSpsFixes: not an SPS initial condition",
              ErrorContext{"", 0, 0, "kind", "sps, sps-sgp4 or sps-tdcp", initialConditionKindName(kind)});
}

InitialCondition spsInitialCondition(const std::vector<SpsEpoch>& epochs, std::size_t first,
                                     const SpsAvailability& availability, const EphemerisSource& ephemeris,
                                     const SpsFixOptions& options, InitialConditionKind kind,
                                     const Sgp4StateFunction& sgp4, const InitialConditionSigmas& sigmas,
                                     std::size_t acquisition_epochs) {
  if (first >= epochs.size()) {
    throw Error(ErrorCode::kInvalidArgument, "SPS initial condition: no epoch to start from",
                ErrorContext{"", 0, 0, "first", "< " + std::to_string(epochs.size()), std::to_string(first)});
  }
  const std::size_t end = std::min(epochs.size(), first + std::max<std::size_t>(acquisition_epochs, 2));
  const std::vector<SpsEpoch> acquisition(epochs.begin() + static_cast<std::ptrdiff_t>(first),
                                          epochs.begin() + static_cast<std::ptrdiff_t>(end));
  const SpsFixSeries series = computeSpsFixes(acquisition, availability, ephemeris, options);
  return initialFromSpsFixes(series, kind, epochs[first].t_tag, sgp4, sigmas);
}

SpsFixReinit::SpsFixReinit(const SpsFixSeries& fixes, InitialConditionSigmas sigmas, double max_pair_gap_s)
    : fixes_(fixes), sigmas_(sigmas), max_pair_gap_s_(max_pair_gap_s) {}

std::optional<InitialCondition> SpsFixReinit::at(const MeasurementEpoch& epoch) const {
  const std::vector<KinematicFix>& f = fixes_.fixes;
  const auto it = firstFrom(f, epoch.t);
  if (it == f.end() || std::abs((it->t - epoch.t).toSeconds()) > kTimeTolS) return std::nullopt;
  if (it->v_itrf_mps) return initialFromSpsAndCarrierPhase(*it, sigmas_);
  if (it != f.begin()) {
    const auto prev = std::prev(it);
    const double dt = (it->t - prev->t).toSeconds();
    if (dt > 0.0 && dt <= max_pair_gap_s_) return fromPair(*prev, *it, sigmas_);
  }
  return std::nullopt;
}

}  // namespace ogns::orbit
