#include "core/gnss/sps.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "core/frames/geodetic.h"
#include "core/frames/sagnac.h"
#include "core/gnss/gps_constants.h"
#include "core/gnss/ionosphere.h"
#include "core/gnss/troposphere.h"
#include "core/gnss/velocity.h"

namespace ogns {

namespace {

constexpr double c = gps::kSpeedOfLight;
constexpr double kLambda1 = gps::kWavelengthL1;
constexpr double kLambda2 = gps::kWavelengthL2;
constexpr double kNaN = SpsSatelliteObs::kNaN;
constexpr std::size_t kMaxSats = 40;  // GPS satellites in one epoch (32 + room)
constexpr double kHalfPi = 1.5707963267948966;
constexpr double kOmega = gps::kOmegaEarth;

// Rz(theta) r for the tiny angles of the signal flight (|theta| < 1e-4 rad:
// the series is exact to 1e-17), the rotation of core/frames/sagnac.h
// without its sine and cosine calls.
inline Eigen::Vector3d rotateSmall(const Eigen::Vector3d& r, double th) {
  const double t2 = th * th;
  const double co = 1.0 - 0.5 * t2, si = th * (1.0 - t2 / 6.0);
  return {co * r.x() + si * r.y(), -si * r.x() + co * r.y(), r.z()};
}
constexpr double kTwoPi = 6.283185307179586;

// A held-out satellite whose predicted residual stays within this many
// sigmas for kReadmitEpochs consecutive epochs is used again.
constexpr double kReadmitSigmas = 3.0;
constexpr int kReadmitEpochs = 3;

// An inseparable group (or a subset of it) is excluded only when the
// satellites left give at most this PDOP; otherwise the exclusion is refused
// (kRaimFailed). (Simulated 600 km day, seed 2, 16:44 GPS: G18 excluded
// instead of G10, PDOP 7.9, 66 m off.)
constexpr double kMaxGroupExclusionPdop = 5.0;

// Subset search in an inseparable group: the smallest protection level must
// be at most this fraction of the next passing candidate's.
constexpr double kSubsetPlMargin = 0.5;

// Receivers closer to the Earth's centre than this are not yet located (cold
// start from the centre): no elevations, masks or atmosphere yet [m].
constexpr double kLocatedRadius = 6.0e6;

}  // namespace

const char* spsModeName(SpsMode m) { return m == SpsMode::kThesis ? "thesis" : "best"; }

const char* spsObservableName(SpsObservable o) {
  switch (o) {
    case SpsObservable::kAuto: return "auto";
    case SpsObservable::kC1: return "c1";
    case SpsObservable::kP1: return "p1";
    case SpsObservable::kP2: return "p2";
    case SpsObservable::kIonoFreeP1P2: return "if-p1p2";
    case SpsObservable::kIonoFreeC1P2: return "if-c1p2";
  }
  return "?";
}

const char* receiverClassName(ReceiverClass r) {
  switch (r) {
    case ReceiverClass::kAuto: return "auto";
    case ReceiverClass::kSpace: return "space";
    case ReceiverClass::kGround: return "ground";
  }
  return "?";
}

const char* smoothingModeName(SmoothingMode s) {
  switch (s) {
    case SmoothingMode::kAuto: return "auto";
    case SmoothingMode::kNone: return "none";
    case SmoothingMode::kHatch: return "hatch";
    case SmoothingMode::kDivergenceFree: return "divergence-free";
    case SmoothingMode::kIonoFree: return "iono-free";
    case SmoothingMode::kGraphic: return "graphic";
  }
  return "?";
}

const char* velocityMethodName(VelocityMethod v) {
  switch (v) {
    case VelocityMethod::kAuto: return "auto";
    case VelocityMethod::kNone: return "none";
    case VelocityMethod::kFiniteDifference: return "fd";
    case VelocityMethod::kDoppler: return "doppler";
    case VelocityMethod::kCarrierPhase: return "tdcp";
  }
  return "?";
}

const char* spsQualityName(SpsQuality q) {
  switch (q) {
    case SpsQuality::kValidated: return "validated";
    case SpsQuality::kValidatedAfterExclusion: return "validated_after_exclusion";
    case SpsQuality::kUnvalidated: return "unvalidated";
    case SpsQuality::kRaimFailed: return "raim_failed";
    case SpsQuality::kNoSolution: return "no_solution";
  }
  return "?";
}

const char* spsWeightingName(SpsWeighting w) {
  switch (w) {
    case SpsWeighting::kEqual: return "equal";
    case SpsWeighting::kElevation: return "elevation";
    case SpsWeighting::kSnr: return "snr";
  }
  return "?";
}

const char* tdcpPhaseName(TdcpPhase p) {
  switch (p) {
    case TdcpPhase::kAuto: return "auto";
    case TdcpPhase::kL1: return "l1";
    case TdcpPhase::kIonoFree: return "iono-free";
  }
  return "?";
}

const char* spsSatelliteStatusName(SpsSatelliteStatus s) {
  switch (s) {
    case SpsSatelliteStatus::kUsed: return "used";
    case SpsSatelliteStatus::kExcluded: return "excluded";
    case SpsSatelliteStatus::kBelowMask: return "below_mask";
    case SpsSatelliteStatus::kNoEphemeris: return "no_ephemeris";
    case SpsSatelliteStatus::kNoObservable: return "no_observable";
    case SpsSatelliteStatus::kBadMeasurement: return "bad_measurement";
    case SpsSatelliteStatus::kNotUsed: return "not_used";
  }
  return "?";
}

// ---------------------------------------------------------------------------
// Thesis Algorithm 3.2, Eqs. 3.3-3.6.
ThesisFix solveThesisLeastSquares(std::span<const GpsObservable> obs, const Eigen::Vector3d& r0, double b0_m,
                                  double tol_m, int max_iterations) {
  ThesisFix f;
  f.r_itrf_m = r0;
  f.clock_bias_m = b0_m;
  if (obs.size() < 4) return f;
  double dr_norm = 1.0;  // |dr_hat| = 1 before the loop (Algorithm 3.2, first line)
  while (dr_norm > tol_m && f.iterations < max_iterations) {
    Eigen::Matrix4d gtg = Eigen::Matrix4d::Zero();
    Eigen::Vector4d gtd = Eigen::Vector4d::Zero();
    for (const GpsObservable& o : obs) {
      const Eigen::Vector3d d = o.r_itrf_m - f.r_itrf_m;
      const double range = d.norm();
      const double rho_hat = range + f.clock_bias_m;             // (3.3), c b_hat in metres
      const double drho = rho_hat - o.pseudorange_corrected_m;   // step 1b
      const Eigen::Vector3d los = d / range;                     // step 1c
      const Eigen::Vector4d g(-los.x(), -los.y(), -los.z(), 1.0);  // row of G (3.5)
      gtg.noalias() += g * g.transpose();
      gtd.noalias() += g * drho;
    }
    const Eigen::LDLT<Eigen::Matrix4d> ldlt(gtg);
    if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return f;
    const Eigen::Vector4d dx = ldlt.solve(gtd);  // (3.6)
    if (!dx.allFinite()) return f;
    f.r_itrf_m -= dx.head<3>();  // step 4
    f.clock_bias_m -= dx(3);     // step 5 (c db in metres)
    dr_norm = dx.head<3>().norm();
    ++f.iterations;
  }
  f.converged = dr_norm <= tol_m;
  return f;
}

// ---------------------------------------------------------------------------
// Per-epoch scratch of the best mode.
struct SpsSolver::Work {
  std::size_t n = 0;
  std::array<std::size_t, kMaxSats> result;   // index into SpsSolution::sats
  std::array<double, kMaxSats> code;          // (smoothed) pseudorange [m]
  std::array<int, kMaxSats> nsmooth;
  std::array<double, kMaxSats> tdcp_phase;    // phase for TDCP [m] (NaN: none)
  std::array<double, kMaxSats> snr;
  std::array<GpsObservable, kMaxSats> ob;
  std::array<Eigen::Vector3d, kMaxSats> r_tx;   // satellite at transmission, axes of t_tx
  std::array<double, kMaxSats> tau;             // flight time [s]
  std::array<Eigen::Vector3d, kMaxSats> r_sat;  // rotated to the axes of reception
  std::array<std::uint8_t, kMaxSats> usable;    // has an observable and an ephemeris
  std::array<std::uint8_t, kMaxSats> active;    // in the fit
  std::array<std::uint8_t, kMaxSats> masked;
  std::array<std::uint8_t, kMaxSats> seen_last;  // the satellite was in the previous epoch
  std::array<std::uint8_t, kMaxSats> suspect;    // excluded at an earlier epoch, not yet readmitted
  std::array<std::uint8_t, kMaxSats> consistent; // held out, but consistent with this fix
  std::array<double, kMaxSats> sin_el, sigma, resid, corr;
  std::array<Eigen::Vector3d, kMaxSats> los;
  // Local axes at the current estimate (recomputed when it moves > 100 m).
  bool geo_valid = false;
  Eigen::Vector3d geo_r = Eigen::Vector3d::Zero();
  Geodetic geo;
  Eigen::Matrix3d enu = Eigen::Matrix3d::Identity();
};

SpsSolver::SpsSolver(const EphemerisSource& ephemeris, const SpsOptions& options, const SpsAvailability& a,
                     std::optional<KlobucharCoefficients> klobuchar)
    : eph_(ephemeris),
      opt_(options),
      avail_(a),
      klobuchar_(klobuchar),
      thresholds_(options.raim.p_false_alarm),
      detection_(options.raim.p_false_alarm, options.raim.p_missed_detection, options.raim.p_fault_free),
      work_(std::make_unique<Work>()) {
  auto missing = [](const std::string& what, const std::string& need) {
    throw Error(ErrorCode::kInvalidArgument, "the observation file has no " + need + ": " + what + " is not possible",
                {.field = "observable", .expected = "an observable the file provides", .got = what});
  };
  // Observable.
  observable_ = opt_.observable;
  if (opt_.mode == SpsMode::kThesis) {
    if (observable_ != SpsObservable::kAuto && observable_ != SpsObservable::kC1) {
      throw Error(ErrorCode::kInvalidArgument, "thesis mode uses the L1 C/A code only (Algorithm 3.1)",
                  {.field = "observable", .expected = "c1", .got = spsObservableName(observable_)});
    }
    if (!a.c1) missing("thesis mode (L1 C/A code)", "C1 (L1 C/A pseudorange)");
    observable_ = SpsObservable::kC1;
  } else if (observable_ == SpsObservable::kAuto) {
    if (a.p1 && a.p2) observable_ = SpsObservable::kIonoFreeP1P2;
    else if (a.c1 && a.p2) observable_ = SpsObservable::kIonoFreeC1P2;
    else if (a.c1) observable_ = SpsObservable::kC1;
    else if (a.p1) observable_ = SpsObservable::kP1;
    else if (a.p2) observable_ = SpsObservable::kP2;
    else missing("single-point positioning", "GPS pseudorange (C1, P1 or P2)");
  }
  switch (observable_) {
    case SpsObservable::kC1: if (!a.c1) missing("c1", "C1 (L1 C/A pseudorange)"); break;
    case SpsObservable::kP1: if (!a.p1) missing("p1", "P1 (L1 P(Y) pseudorange)"); break;
    case SpsObservable::kP2: if (!a.p2) missing("p2", "P2 (L2 P(Y) pseudorange)"); break;
    case SpsObservable::kIonoFreeP1P2: if (!a.p1 || !a.p2) missing("if-p1p2", "P1 and P2"); break;
    case SpsObservable::kIonoFreeC1P2: if (!a.c1 || !a.p2) missing("if-c1p2", "C1 and P2"); break;
    case SpsObservable::kAuto: break;
  }
  const bool iono_free = observable_ == SpsObservable::kIonoFreeP1P2 || observable_ == SpsObservable::kIonoFreeC1P2;

  // Smoothing.
  smoothing_ = opt_.mode == SpsMode::kThesis ? SmoothingMode::kNone : opt_.smoothing;
  if (smoothing_ == SmoothingMode::kAuto) {
    if (a.l1 && a.l2) smoothing_ = iono_free ? SmoothingMode::kIonoFree : SmoothingMode::kDivergenceFree;
    else if (a.l1 && !iono_free && observable_ != SpsObservable::kP2) smoothing_ = SmoothingMode::kHatch;
    else smoothing_ = SmoothingMode::kNone;
  }
  auto bad_smoothing = [&](const char* why) {
    throw Error(ErrorCode::kInvalidArgument, std::string("smoothing ") + smoothingModeName(smoothing_) + ": " + why,
                {.field = "smoothing"});
  };
  if (smoothing_ == SmoothingMode::kIonoFree && !(iono_free && a.l1 && a.l2)) {
    bad_smoothing("needs an iono-free observable and both L1 and L2 phases");
  }
  if (smoothing_ == SmoothingMode::kGraphic && !(iono_free && a.l1 && a.c1)) {
    bad_smoothing("needs an iono-free observable, C1 and the L1 phase");
  }
  if (smoothing_ == SmoothingMode::kDivergenceFree && (iono_free || !(a.l1 && a.l2))) {
    bad_smoothing("needs a single-frequency observable and both L1 and L2 phases");
  }
  if (smoothing_ == SmoothingMode::kHatch) {
    if (iono_free) bad_smoothing("an iono-free code is smoothed with the iono-free phase (use iono-free)");
    if (observable_ == SpsObservable::kP2 ? !a.l2 : !a.l1) bad_smoothing("needs the phase of the code's frequency");
  }
  window_ = opt_.smoothing_window > 0 ? opt_.smoothing_window : (smoothing_ == SmoothingMode::kHatch ? 10 : 360);

  // Velocity.
  velocity_ = opt_.mode == SpsMode::kThesis ? VelocityMethod::kFiniteDifference : opt_.velocity;
  if (velocity_ == VelocityMethod::kAuto) {
    velocity_ = a.d1 ? VelocityMethod::kDoppler : a.l1 ? VelocityMethod::kCarrierPhase : VelocityMethod::kFiniteDifference;
  }
  if (velocity_ == VelocityMethod::kDoppler && !a.d1) {
    throw Error(ErrorCode::kInvalidArgument, "the observation file has no L1 Doppler (D1): use tdcp or fd",
                {.field = "velocity", .expected = "tdcp, fd or none", .got = "doppler"});
  }
  tdcp_phase_ = opt_.tdcp_phase == TdcpPhase::kAuto ? (a.l2 ? TdcpPhase::kIonoFree : TdcpPhase::kL1) : opt_.tdcp_phase;
  if (velocity_ == VelocityMethod::kCarrierPhase && (!a.l1 || (tdcp_phase_ == TdcpPhase::kIonoFree && !a.l2))) {
    throw Error(ErrorCode::kInvalidArgument, "the observation file has no L1 (and L2) phase: use doppler or fd",
                {.field = "velocity", .expected = "doppler, fd or none", .got = "tdcp"});
  }

  // Code noise at zenith by observable (raw, before smoothing). BlackJack and
  // geodetic receivers: C/A and P codes ~0.3-0.5 m; the iono-free
  // combination multiplies white noise by sqrt(2.546^2 + 1.546^2) = 2.98.
  if (opt_.sigma_code_m > 0.0) {
    sigma_code_ = opt_.sigma_code_m;
  } else {
    sigma_code_ = iono_free ? 0.5 : 0.3;
  }
  receiver_ = opt_.receiver;
  reset();
}

SpsSolver::~SpsSolver() = default;
SpsSolver::SpsSolver(SpsSolver&&) noexcept = default;

void SpsSolver::reset() {
  sat_ = {};
  have_fix_ = false;
  fix_epoch_ = -10;
  fix_has_v_ = false;
  if (opt_.receiver == ReceiverClass::kAuto) receiver_ = ReceiverClass::kAuto;
}

std::vector<SatelliteId> SpsSolver::suspects() const {
  std::vector<SatelliteId> v;
  for (int prn = 1; prn <= 32; ++prn) {
    if (sat_[static_cast<std::size_t>(prn)].suspect) v.push_back({GnssSystem::kGps, prn});
  }
  return v;
}

void SpsSolver::markSuspect(std::span<const SatelliteId> sats) {
  for (const SatelliteId& id : sats) {
    if (id.system != GnssSystem::kGps || id.prn < 1 || id.prn > 32) continue;
    SatState& s = sat_[static_cast<std::size_t>(id.prn)];
    s.suspect = true;
    s.consistent_epochs = 0;
  }
}

GpsSignal SpsSolver::signal() const {
  switch (observable_) {
    case SpsObservable::kC1: return GpsSignal::kL1CA;
    case SpsObservable::kP1: return GpsSignal::kL1P;
    case SpsObservable::kP2: return GpsSignal::kL2P;
    default: return GpsSignal::kIonoFreeL1L2;
  }
}

double SpsSolver::codeOf(const SpsSatelliteObs& o) const {
  switch (observable_) {
    case SpsObservable::kC1: return o.c1_m;
    case SpsObservable::kP1: return o.p1_m;
    case SpsObservable::kP2: return o.p2_m;
    case SpsObservable::kIonoFreeP1P2: return iono::ionoFree(o.p1_m, o.p2_m);
    case SpsObservable::kIonoFreeC1P2: return iono::ionoFree(o.c1_m, o.p2_m);
    case SpsObservable::kAuto: break;
  }
  return kNaN;
}

double SpsSolver::smoothingPhaseOf(double l1, double l2, double c1) const {
  switch (smoothing_) {
    case SmoothingMode::kIonoFree: return iono::ionoFree(l1, l2);
    case SmoothingMode::kGraphic: return 0.5 * (c1 + l1);
    case SmoothingMode::kDivergenceFree:
      return observable_ == SpsObservable::kP2 ? iono::divergenceFreeL2(l1, l2) : iono::divergenceFreeL1(l1, l2);
    case SmoothingMode::kHatch: return observable_ == SpsObservable::kP2 ? l2 : l1;
    default: return kNaN;
  }
}

double SpsSolver::tdcpPhaseOf(double l1, double l2) const {
  return tdcp_phase_ == TdcpPhase::kIonoFree ? iono::ionoFree(l1, l2) : l1;
}

bool SpsSolver::solve(const SpsEpoch& epoch, SpsSolution& out) {
  std::vector<SpsSatelliteResult> keep = std::move(out.sats);
  out = SpsSolution{};
  out.sats = std::move(keep);
  out.sats.clear();
  out.t_tag = epoch.t_tag;
  out.t_gps = epoch.t_tag;
  out.receiver = receiver_;
  if (epoch.flag != kEpochOk && epoch.flag != kEpochPowerFailure) {
    ++stats_.event_epochs;
    out.quality = SpsQuality::kNoSolution;
    return false;
  }
  if (epoch.flag == kEpochPowerFailure) {
    // Power failure between the epochs: phase continuity and clock cannot be trusted.
    for (SatState& s : sat_) {
      s.arc.reset();
      s.hatch.reset();
      s.prev_valid = false;
    }
    have_fix_ = false;
  }
  ++stats_.epochs;
  const bool ok = opt_.mode == SpsMode::kThesis ? solveThesis(epoch, out) : solveBest(epoch, out);
  finishEpoch(epoch, out);
  ++epoch_index_;
  return ok;
}

void SpsSolver::finishEpoch(const SpsEpoch&, SpsSolution& out) {
  if (!out.has_position) out.quality = SpsQuality::kNoSolution;
  stats_.by_quality[static_cast<std::size_t>(out.quality)]++;
  if (out.has_position) ++stats_.with_position;
  stats_.exclusions += out.excluded;
  if (out.fde_ambiguous) ++stats_.ambiguous_epochs;
  if (out.clock_jump) ++stats_.clock_jumps;
  stats_.velocity_by_method[static_cast<std::size_t>(out.has_velocity ? out.velocity_method : VelocityMethod::kNone)]++;
  stats_.velocity_exclusions += out.velocity_excluded;
  for (const SpsSatelliteResult& s : out.sats) {
    if (s.status == SpsSatelliteStatus::kNoEphemeris) ++stats_.no_ephemeris;
    if (s.status == SpsSatelliteStatus::kNoObservable) ++stats_.no_observable;
    if (s.status == SpsSatelliteStatus::kBelowMask) ++stats_.below_mask;
  }
  if (out.has_position) {
    have_fix_ = true;
    fix_epoch_ = epoch_index_;
    fix_t_tag_ = out.t_tag;
    fix_r_ = out.r_itrf_m;
    fix_b_m_ = out.clock_bias_m;
    fix_has_v_ = out.has_velocity;
    fix_v_ = out.v_itrf_mps;
    fix_drift_mps_ = out.has_velocity ? out.clock_drift_mps : 0.0;
  }
}

// ---------------------------------------------------------------------------
bool SpsSolver::solveThesis(const SpsEpoch& epoch, SpsSolution& out) {
  // Algorithm 3.1 exactly as the thesis states it: L1 C/A, relativity and
  // TGD in b_s, Sagnac angle omega rho / c from the raw pseudorange.
  SensorModelOptions smo;
  smo.signal = GpsSignal::kL1CA;
  smo.flight_time = FlightTimeModel::kRawPseudorange;
  std::array<GpsObservable, kMaxSats> obs;
  std::array<std::size_t, kMaxSats> res_index;
  std::size_t n = 0;
  out.tracked = static_cast<int>(epoch.sats.size());
  for (const SpsSatelliteObs& o : epoch.sats) {
    SpsSatelliteResult r;
    r.sat = o.sat;
    if (!SpsSatelliteObs::has(o.c1_m)) {
      r.status = SpsSatelliteStatus::kNoObservable;
    } else if (n < kMaxSats) {
      const GpsObservable ob = computeGpsObservable(eph_, epoch.t_tag, {o.sat, o.c1_m}, smo);
      r.eph_status = ob.status;
      if (ob.flags & kObsBadPseudorange) {
        r.status = SpsSatelliteStatus::kBadMeasurement;
      } else if (!ob.usable()) {
        r.status = SpsSatelliteStatus::kNoEphemeris;
      } else {
        r.status = SpsSatelliteStatus::kUsed;
        obs[n] = ob;
        res_index[n] = out.sats.size();
        ++n;
      }
    }
    out.sats.push_back(r);
  }
  const Eigen::Vector3d r0 = have_fix_ ? fix_r_ : Eigen::Vector3d::Zero();
  const double b0 = have_fix_ ? fix_b_m_ : 0.0;
  const ThesisFix f = solveThesisLeastSquares(std::span(obs.data(), n), r0, b0, 1e-3, 20);
  out.iterations = f.iterations;
  out.converged = f.converged;
  const double rn = f.r_itrf_m.norm();
  if (n < 4 || !f.converged || rn < kLocatedRadius * 0.5 || rn > 1e8) {
    for (SpsSatelliteResult& r : out.sats) {
      if (r.status == SpsSatelliteStatus::kUsed) r.status = SpsSatelliteStatus::kNotUsed;
    }
    return false;
  }
  out.has_position = true;
  out.r_itrf_m = f.r_itrf_m;
  out.clock_bias_m = f.clock_bias_m;
  out.t_gps = epoch.t_tag - Duration::seconds(f.clock_bias_m / c);
  out.used = static_cast<int>(n);
  out.quality = SpsQuality::kUnvalidated;
  const Eigen::Matrix3d enu = enuRotation(f.r_itrf_m);
  std::array<Eigen::Vector3d, kMaxSats> los;
  double ss = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d d = obs[i].r_itrf_m - f.r_itrf_m;
    los[i] = d.normalized();
    SpsSatelliteResult& r = out.sats[res_index[i]];
    r.residual_m = obs[i].pseudorange_corrected_m - (d.norm() + f.clock_bias_m);
    r.sigma_m = 1.0;
    const Eigen::Vector3d e = enu * los[i];
    r.elevation_rad = std::asin(std::clamp(e.z(), -1.0, 1.0));
    r.azimuth_rad = std::atan2(e.x(), e.y());
    ss += r.residual_m * r.residual_m;
  }
  out.residual_rms_m = std::sqrt(ss / static_cast<double>(n));
  out.dops = computeDops(std::span(los.data(), n), f.r_itrf_m);
  // Velocity and clock drift by finite differences of consecutive fixes.
  if (have_fix_ && fix_epoch_ == epoch_index_ - 1) {
    const double dt = (epoch.t_tag - fix_t_tag_).toSeconds();
    if (dt > 0.0 && dt <= opt_.max_velocity_gap_s) {
      out.has_velocity = true;
      out.velocity_method = VelocityMethod::kFiniteDifference;
      out.v_itrf_mps = (f.r_itrf_m - r0) / dt;
      out.clock_drift_mps = (f.clock_bias_m - b0) / dt;
    }
  }
  return true;
}

// ---------------------------------------------------------------------------
bool SpsSolver::solveBest(const SpsEpoch& epoch, SpsSolution& out) {
  Work& w = *work_;
  w.n = 0;
  w.geo_valid = false;
  const double t_s = epoch.t_tag.gpsSeconds();
  const double dt_fix = have_fix_ ? (epoch.t_tag - fix_t_tag_).toSeconds() : 0.0;
  const bool prev_is_fix = have_fix_ && fix_epoch_ == epoch_index_ - 1 && dt_fix > 0.0 &&
                           dt_fix <= opt_.max_velocity_gap_s;
  const bool space_known = receiver_ == ReceiverClass::kSpace;

  // A priori from the last fix, propagated (thesis: "starting with an a
  // priori estimate"; here with the velocity and, in orbit, the free-fall
  // acceleration).
  bool have_prior = have_fix_ && dt_fix > 0.0 && dt_fix < 1800.0;
  Eigen::Vector3d r_prior = Eigen::Vector3d::Zero();
  double b_prior = 0.0;
  if (have_prior) {
    r_prior = fix_r_;
    if (fix_has_v_) {
      r_prior += fix_v_ * dt_fix;
      if (space_known) r_prior += 0.5 * itrfFreeFallAcceleration(fix_r_, fix_v_) * dt_fix * dt_fix;
    }
    b_prior = fix_b_m_ + fix_drift_mps_ * dt_fix;
  }

  // --- 1. measurements, receiver clock jumps seen by code against phase, arcs, smoothing.
  out.tracked = static_cast<int>(epoch.sats.size());
  struct Pre {
    double raw, phi, l1, l2;
    bool continuing;
  };
  std::array<Pre, kMaxSats> pre;
  std::array<double, kMaxSats> innov;
  std::size_t n_innov = 0;
  const std::size_t nsat = std::min(epoch.sats.size(), kMaxSats);
  for (std::size_t k = 0; k < nsat; ++k) {
    const SpsSatelliteObs& o = epoch.sats[k];
    Pre& p = pre[k];
    p.raw = codeOf(o);
    p.l1 = SpsSatelliteObs::has(o.l1_cyc) ? o.l1_cyc * kLambda1 : kNaN;
    p.l2 = SpsSatelliteObs::has(o.l2_cyc) ? o.l2_cyc * kLambda2 : kNaN;
    p.phi = smoothing_ == SmoothingMode::kNone ? kNaN : smoothingPhaseOf(p.l1, p.l2, o.c1_m);
    const SatState& s = sat_[static_cast<std::size_t>(o.sat.prn)];
    p.continuing = o.sat.prn >= 1 && o.sat.prn <= 32 && s.hatch.active() && s.last_epoch == epoch_index_ - 1 &&
                   !std::isnan(p.raw) && !std::isnan(p.phi);
    if (p.continuing) innov[n_innov++] = p.raw - (s.hatch.value() + (p.phi - s.hatch.lastPhase()));
  }
  double code_phase_jump = 0.0;
  if (n_innov >= 2) {
    std::array<double, kMaxSats> sorted = innov;
    std::sort(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(n_innov));
    const double med = sorted[n_innov / 2];
    bool common = std::abs(med) > 1000.0;
    for (std::size_t i = 0; common && i < n_innov; ++i) common = std::abs(innov[i] - med) < 100.0;
    if (common) {
      code_phase_jump = med;
      ++stats_.code_phase_jumps;
    }
  }

  for (std::size_t k = 0; k < nsat; ++k) {
    const SpsSatelliteObs& o = epoch.sats[k];
    SpsSatelliteResult res;
    res.sat = o.sat;
    const std::size_t ri = out.sats.size();
    if (o.sat.prn < 1 || o.sat.prn > 32) {
      res.status = SpsSatelliteStatus::kBadMeasurement;
      out.sats.push_back(res);
      continue;
    }
    SatState& s = sat_[static_cast<std::size_t>(o.sat.prn)];
    const Pre& p = pre[k];
    if (code_phase_jump != 0.0 && p.continuing) {
      s.hatch.shiftPhase(-code_phase_jump);
      s.arc.shiftPhase(-code_phase_jump);
    }
    const double p1_for_mw = SpsSatelliteObs::has(o.p1_m) ? o.p1_m : o.c1_m;
    const std::uint8_t breaks = s.arc.update(t_s, p.l1, p.l2, p1_for_mw, o.p2_m, o.lli1, o.lli2, opt_.arcs);
    res.arc_breaks = breaks;
    for (int b = 0; b < kArcBreakKinds; ++b) {
      if (breaks & (1u << b)) ++stats_.arc_breaks[static_cast<std::size_t>(b)];
    }
    const bool seen_last = s.last_epoch == epoch_index_ - 1;
    s.last_epoch = epoch_index_;
    if (std::isnan(p.raw)) {
      res.status = SpsSatelliteStatus::kNoObservable;
      s.hatch.reset();
      s.prev_valid = false;
      out.sats.push_back(res);
      continue;
    }
    double code = p.raw;
    int ns = 0;
    if (smoothing_ != SmoothingMode::kNone && !std::isnan(p.phi)) {
      if (breaks != 0 || !s.hatch.active() || !seen_last) {
        s.hatch.restart(p.raw, p.phi);
      } else {
        s.hatch.update(p.raw, p.phi, window_);
      }
      code = s.hatch.value();
      ns = s.hatch.count();
    } else {
      s.hatch.reset();
    }
    res.smoothing_count = ns;
    const std::size_t i = w.n++;
    w.result[i] = ri;
    w.code[i] = code;
    w.nsmooth[i] = std::max(ns, 1);
    w.tdcp_phase[i] = (breaks & (kArcNoPhase)) ? kNaN : tdcpPhaseOf(p.l1, p.l2);
    w.snr[i] = o.s1;
    w.seen_last[i] = seen_last ? 1 : 0;
    w.suspect[i] = s.suspect ? 1 : 0;
    out.sats.push_back(res);
  }

  // --- 2. Algorithm 3.1 on the chosen pseudoranges. The flight time for
  // the Sagnac rotation starts from the corrected pseudorange and is
  // replaced by the geometric one at every least-squares iteration below.
  SensorModelOptions smo;
  smo.signal = signal();
  smo.flight_time = FlightTimeModel::kCorrectedPseudorange;
  std::size_t n_usable = 0;
  for (std::size_t i = 0; i < w.n; ++i) {
    SpsSatelliteResult& res = out.sats[w.result[i]];
    w.ob[i] = computeGpsObservable(eph_, epoch.t_tag, {res.sat, w.code[i]}, smo);
    res.eph_status = w.ob[i].status;
    w.usable[i] = 0;
    if (w.ob[i].flags & kObsBadPseudorange) {
      res.status = SpsSatelliteStatus::kBadMeasurement;
    } else if (!w.ob[i].usable()) {
      res.status = SpsSatelliteStatus::kNoEphemeris;
    } else {
      w.usable[i] = 1;
      ++n_usable;
      w.tau[i] = w.ob[i].flight_time_s;
      w.r_tx[i] = rotateSmall(w.ob[i].r_itrf_m, -kOmega * w.tau[i]);
      w.r_sat[i] = w.ob[i].r_itrf_m;
    }
  }

  // --- 3. Weighted least squares with RAIM/FDE.
  const bool single_freq = observable_ == SpsObservable::kC1 || observable_ == SpsObservable::kP1 ||
                           observable_ == SpsObservable::kP2;
  const double iono_factor = observable_ == SpsObservable::kP2 ? gps::kGammaL1L2 : 1.0;
  const double tow = epoch.t_tag.gpsWeekTow().tow;

  // One converged fit on the active set, from (r, b). Sets w.resid, w.sigma, w.sin_el, w.los.
  auto fit = [&](Eigen::Vector3d& r, double& b, bool atmosphere, int& iterations) -> bool {
    const double mask = receiver_ == ReceiverClass::kGround ? opt_.elevation_mask_ground_rad
                        : receiver_ == ReceiverClass::kSpace ? opt_.elevation_mask_space_rad
                                                             : -2.0;
    const double sin_mask = mask <= -kHalfPi ? -2.0 : std::sin(mask);
    const double emin = opt_.min_weight_elevation_rad;
    const double sin_emin = std::sin(emin);
    for (int it = 0; it <= opt_.max_iterations; ++it) {
      const bool located = r.norm() > kLocatedRadius;
      // The local axes move with r; 100 m changes an elevation by < 2e-5 rad.
      if (located && (!w.geo_valid || (r - w.geo_r).squaredNorm() > 1e4)) {
        w.geo = itrfToGeodetic(r);
        const double sl = std::sin(w.geo.lat_rad), cl = std::cos(w.geo.lat_rad);
        const double so = std::sin(w.geo.lon_rad), co = std::cos(w.geo.lon_rad);
        w.enu << -so, co, 0.0, -sl * co, -sl * so, cl, cl * co, cl * so, sl;
        w.geo_r = r;
        w.geo_valid = true;
      }
      Eigen::Matrix4d nm = Eigen::Matrix4d::Zero();
      Eigen::Vector4d rhs = Eigen::Vector4d::Zero();
      int m = 0;
      for (std::size_t i = 0; i < w.n; ++i) {
        if (!w.usable[i] || w.masked[i]) continue;
        // Sagnac rotation (thesis Eq. 3.2) with the geometric flight time at
        // the current r: one fixed-point step per iteration.
        const double tau = (rotateSmall(w.r_tx[i], kOmega * w.tau[i]) - r).norm() / c;
        w.tau[i] = tau;
        w.r_sat[i] = rotateSmall(w.r_tx[i], kOmega * tau);
        const Eigen::Vector3d d = w.r_sat[i] - r;
        const double range = d.norm();
        const Eigen::Vector3d e = d / range;
        w.los[i] = e;
        double corr = 0.0;
        double sin_el = 1.0;
        if (located) {
          sin_el = w.enu.row(2).dot(e);
          w.sin_el[i] = sin_el;
          if (sin_el < sin_mask) {
            w.masked[i] = 1;
            w.active[i] = 0;
            continue;
          }
          if (atmosphere) {
            const Eigen::Vector3d le = w.enu * e;
            const double el = std::asin(std::clamp(sin_el, -1.0, 1.0));
            double az = std::atan2(le.x(), le.y());
            if (az < 0.0) az += kTwoPi;
            if (opt_.apply_troposphere) corr += saastamoinenDelay(w.geo.lat_rad, w.geo.height_m, el).slant_m;
            if (single_freq && opt_.apply_klobuchar && klobuchar_) {
              corr += c * iono_factor * klobucharDelayL1(*klobuchar_, w.geo.lat_rad, w.geo.lon_rad, az, el, tow);
            }
          }
        } else {
          w.sin_el[i] = 0.0;
        }
        w.corr[i] = corr;
        w.resid[i] = w.ob[i].pseudorange_corrected_m - (range + b + corr);
        // A priori sigma: elevation or SNR law for the noise, reduced by the
        // smoothing length, plus the SISRE floor.
        double s2 = sigma_code_ * sigma_code_;
        if (located && opt_.weighting == SpsWeighting::kElevation) {
          const double se = std::max(sin_el, sin_emin);
          s2 *= 0.5 + 0.5 / (se * se);
          // Below emin (a LEO sees satellites under its horizon, through the
          // limb) the noise keeps growing: x2 at 0 deg, x3 at -emin.
          if (sin_el < sin_emin && emin > 0.0) {
            const double k = 1.0 + (emin - std::asin(std::clamp(sin_el, -1.0, 1.0))) / emin;
            s2 *= k * k;
          }
        } else if (located && opt_.weighting == SpsWeighting::kSnr && !std::isnan(w.snr[i]) && w.snr[i] > 10.0 &&
                   w.snr[i] < 70.0) {
          const double snr = std::clamp(w.snr[i], 20.0, 55.0);
          s2 *= std::pow(10.0, (45.0 - snr) / 10.0);
        }
        s2 = s2 / w.nsmooth[i] + opt_.sigma_floor_m * opt_.sigma_floor_m;
        w.sigma[i] = std::sqrt(s2);
        if (!w.active[i]) continue;
        const Eigen::Vector4d g(-e.x(), -e.y(), -e.z(), 1.0);
        const double wt = located ? 1.0 / s2 : 1.0;
        nm.noalias() += wt * g * g.transpose();
        rhs.noalias() += wt * w.resid[i] * g;
        ++m;
      }
      if (m < 4) return false;
      const Eigen::LLT<Eigen::Matrix4d> llt(nm);
      if (llt.info() != Eigen::Success) return false;
      const Eigen::Vector4d dx = llt.solve(rhs);
      if (!dx.allFinite()) return false;
      iterations = it + 1;
      if (it == opt_.max_iterations) return false;
      r += dx.head<3>();
      b += dx(3);
      if (dx.head<3>().norm() < opt_.convergence_m && located) {
        // Final residuals at the converged state (no further update).
        for (std::size_t i = 0; i < w.n; ++i) {
          if (!w.usable[i] || w.masked[i]) continue;
          const Eigen::Vector3d d = w.r_sat[i] - r;
          w.resid[i] = w.ob[i].pseudorange_corrected_m - (d.norm() + b + w.corr[i]);
          w.los[i] = d.normalized();
        }
        return true;
      }
    }
    return false;
  };

  struct FixResult {
    bool ok = false;
    Eigen::Vector3d r = Eigen::Vector3d::Zero();
    double b = 0.0;
    int iterations = 0, excluded = 0, held_out = 0, dof = 0;
    double t = 0.0, thr = 0.0;
    SpsQuality quality = SpsQuality::kNoSolution;
    bool ambiguous = false;  // inseparable hypotheses met (see SpsSolution::fde_ambiguous)
    int group = 0;           // size of the largest inseparable group
  };
  auto fixWithFde = [&](Eigen::Vector3d r, double b, bool atmosphere) -> FixResult {
    FixResult fr;
    // Exclusion memory: satellites excluded at an earlier epoch stay out
    // until they have been consistent with the fix of the others for
    // kReadmitEpochs epochs, as long as the others can still give a fix (4);
    // with exactly 4 others the fix is not validated, which is better than
    // validating one that contains a known-faulty satellite (a fault that a
    // 5-satellite test with one degree of freedom often cannot see).
    std::size_t clean = 0;
    for (std::size_t i = 0; i < w.n; ++i) {
      w.masked[i] = 0;
      if (w.usable[i] && !w.suspect[i]) ++clean;
    }
    const bool use_memory = opt_.raim.enabled && opt_.exclusion_memory && clean >= 4;
    for (std::size_t i = 0; i < w.n; ++i) {
      w.active[i] = w.usable[i] && !(use_memory && w.suspect[i]);
      w.consistent[i] = 0;
      if (w.usable[i] && !w.active[i]) ++fr.held_out;
    }
    for (;;) {
      int iters = 0;
      if (!fit(r, b, atmosphere, iters)) return fr;
      fr.iterations += iters;
      std::array<Eigen::Vector4d, kMaxSats> g;
      std::array<double, kMaxSats> sg, h;
      std::array<std::size_t, kMaxSats> idx;
      std::size_t m = 0;
      double t = 0.0;
      for (std::size_t i = 0; i < w.n; ++i) {
        if (!w.active[i]) continue;
        g[m] = Eigen::Vector4d(-w.los[i].x(), -w.los[i].y(), -w.los[i].z(), 1.0);
        sg[m] = w.sigma[i];
        idx[m] = i;
        t += (w.resid[i] / w.sigma[i]) * (w.resid[i] / w.sigma[i]);
        ++m;
      }
      if (fr.held_out > 0 && m == 4) {
        // Holding the suspects out leaves exactly 4: use them when their
        // geometry gives a publishable fix (GDOP <= max_gdop), otherwise
        // test all satellites again. (GRACE-A 2007-03-21 08:56:40: 4 clean
        // satellites at PDOP 20 give 9.7 m, the 5 with G25's 14 m code
        // bias 36.8 m, validated by a test with one degree of freedom.)
        // With the separability check, also PDOP <= kMaxGroupExclusionPdop
        // when the full set has two or more degrees of freedom (6+
        // satellites), so that its test can identify: 4 satellites at PDOP
        // 13-15 turned 4 m code errors into 55-60 m (simulated 500 km day,
        // seed 6, 10:58 GPS; 550 km, seed 7, 11:36). (The same for 5+ held-in
        // satellites fixed a 52 m epoch of another simulated day but brought
        // G25's bias back on GRACE-A, 11:54 UTC, 36 m: not done.)
        std::array<Eigen::Vector3d, 4> l4;
        for (std::size_t j = 0; j < 4; ++j) l4[j] = w.los[idx[j]];
        const Dops d = computeDops(l4, w.enu);
        std::size_t n_all = 0;
        for (std::size_t i = 0; i < w.n; ++i) n_all += (w.usable[i] && !w.masked[i]) ? 1 : 0;
        const bool too_weak = opt_.raim.separability && n_all >= 6 && d.valid && d.pdop > kMaxGroupExclusionPdop;
        if (!d.valid || d.gdop > opt_.max_gdop || too_weak) {
          for (std::size_t i = 0; i < w.n; ++i) w.active[i] = w.usable[i] && !w.masked[i];
          fr.held_out = 0;
          continue;
        }
      }
      fr.ok = true;
      fr.r = r;
      fr.b = b;
      fr.dof = static_cast<int>(m) - 4;
      fr.t = t;
      if (!opt_.raim.enabled || fr.dof < 1) {
        fr.quality = SpsQuality::kUnvalidated;
        fr.thr = 0.0;
        return fr;
      }
      fr.thr = thresholds_(fr.dof);
      if (t <= fr.thr) {
        fr.quality = (fr.excluded > 0 || fr.held_out > 0) ? SpsQuality::kValidatedAfterExclusion : SpsQuality::kValidated;
        // Predicted residuals of the held-out satellites, normalised by
        // sqrt(sigma^2 + g^T Q g) (Q of the fit without them).
        Eigen::Matrix4d nmat = Eigen::Matrix4d::Zero();
        for (std::size_t j = 0; j < m; ++j) nmat.noalias() += g[j] * g[j].transpose() / (sg[j] * sg[j]);
        const Eigen::LDLT<Eigen::Matrix4d> ldlt(nmat);
        for (std::size_t i = 0; i < w.n; ++i) {
          w.consistent[i] = 0;
          if (!w.usable[i] || w.masked[i] || w.active[i]) continue;
          const Eigen::Vector4d gi(-w.los[i].x(), -w.los[i].y(), -w.los[i].z(), 1.0);
          const double var = w.sigma[i] * w.sigma[i] + gi.dot(ldlt.solve(gi));
          w.consistent[i] = std::abs(w.resid[i]) < kReadmitSigmas * std::sqrt(var) ? 1 : 0;
        }
        return fr;
      }
      if (static_cast<int>(m) - 1 < opt_.raim.min_remaining || fr.excluded >= opt_.raim.max_exclusions ||
          !leverages(std::span(g.data(), m), std::span(sg.data(), m), 4, std::span(h.data(), m))) {
        fr.quality = SpsQuality::kRaimFailed;
        return fr;
      }
      if (opt_.raim.separability) {
        // Identification with a separability check (raim.h
        // separabilityGroup): when the observed w-tests cannot tell the
        // largest from others, excluding only the largest may remove a good
        // satellite and keep the faulty one (GRACE-A 2007-03-21 04:54 UTC:
        // the zenith G07 excluded instead of G02, the fix 64 m off with a
        // 0.46 m residual RMS). The inseparable group is excluded together
        // when at least min_remaining satellites stay to test the rest;
        // otherwise the exclusion is refused and the fix is not trusted.
        std::array<double, kMaxSats> rv;
        std::array<std::uint8_t, kMaxSats> grp;
        for (std::size_t j = 0; j < m; ++j) rv[j] = w.resid[idx[j]];
        double max_rho = 0.0;
        const int kk = separabilityGroup(std::span(g.data(), m), std::span(sg.data(), m), std::span(rv.data(), m),
                                         opt_.raim.separability_sigmas, std::span(grp.data(), m), max_rho);
        if (kk < 0) {
          fr.quality = SpsQuality::kRaimFailed;
          return fr;
        }
        int gs = 0;
        for (std::size_t j = 0; j < m; ++j) gs += grp[j];
        if (gs > 1) {
          fr.ambiguous = true;
          fr.group = std::max(fr.group, gs);
          bool refuse = static_cast<int>(m) - gs < opt_.raim.min_remaining || fr.excluded + gs > opt_.raim.max_exclusions;
          if (!refuse) {
            // The rest must still be a geometry worth publishing: a group
            // exclusion that leaves PDOP 21 (GRACE-A 04:54:16 UTC, a fresh
            // solver: G02, G07, G10 out, 5 left) passes its test with the
            // raw code noise amplified to 64 m, and the memory then keeps
            // the zenith satellite out. Refusing instead leaves the epoch
            // kRaimFailed; the next epoch tests again.
            std::array<Eigen::Vector3d, kMaxSats> lr;
            std::size_t nr = 0;
            for (std::size_t j = 0; j < m; ++j) {
              if (!grp[j]) lr[nr++] = w.los[idx[j]];
            }
            const Dops d = computeDops(std::span(lr.data(), nr), w.enu);
            refuse = !d.valid || d.pdop > kMaxGroupExclusionPdop;
          }
          if (refuse && gs <= 6) {
            // Subset search inside the inseparable group (single and pair
            // exclusions that leave min_remaining satellites): of the subsets
            // whose fit passes the test, the one with the smallest 3-D
            // protection level (raimProtection) is excluded. The wrong
            // single exclusion of a zenith satellite passes with a small
            // residual but its fix is poorly protected (GRACE-A 04:54:16 UTC:
            // G07 out, PDOP 6.7, 64 m off; G02 + G10 out, PDOP 2.2, 9 m).
            // This is how ARAIM chooses among exclusion candidates by their
            // protection after exclusion (Blanch et al. 2015, "Baseline
            // advanced RAIM user algorithm and possible improvements", IEEE
            // TAES 51(1)), restricted to the inseparable group.
            std::array<std::size_t, 6> members;
            std::size_t nm = 0;
            for (std::size_t j = 0; j < m; ++j) {
              if (grp[j]) members[nm++] = idx[j];
            }
            std::array<std::uint8_t, kMaxSats> saved;
            std::copy(w.active.begin(), w.active.end(), saved.begin());
            double best_pl = std::numeric_limits<double>::infinity(), second_pl = best_pl;
            std::size_t best_a = kMaxSats, best_b = kMaxSats;
            for (std::size_t a = 0; a < nm; ++a) {
              for (std::size_t bb = a; bb < nm; ++bb) {
                const int out_n = bb == a ? 1 : 2;
                if (static_cast<int>(m) - out_n < opt_.raim.min_remaining) continue;
                std::copy(saved.begin(), saved.end(), w.active.begin());
                w.active[members[a]] = 0;
                w.active[members[bb]] = 0;
                Eigen::Vector3d r2 = r;
                double b2 = b;
                int it2 = 0;
                if (!fit(r2, b2, atmosphere, it2)) continue;
                std::array<Eigen::Vector4d, kMaxSats> g2;
                std::array<double, kMaxSats> s2;
                std::size_t m2 = 0;
                double t2 = 0.0;
                for (std::size_t i = 0; i < w.n; ++i) {
                  if (!w.active[i]) continue;
                  g2[m2] = Eigen::Vector4d(-w.los[i].x(), -w.los[i].y(), -w.los[i].z(), 1.0);
                  s2[m2] = w.sigma[i];
                  t2 += (w.resid[i] / w.sigma[i]) * (w.resid[i] / w.sigma[i]);
                  ++m2;
                }
                if (m2 < 5 || t2 > thresholds_(static_cast<int>(m2) - 4)) continue;
                std::array<Eigen::Vector3d, kMaxSats> l2;
                for (std::size_t j = 0; j < m2; ++j) l2[j] = -g2[j].head<3>();
                const Dops d2 = computeDops(std::span(l2.data(), m2), w.enu);
                if (!d2.valid || d2.pdop > kMaxGroupExclusionPdop) continue;  // as for the group
                const RaimProtection pl =
                    raimProtection(std::span(g2.data(), m2), std::span(s2.data(), m2), w.enu, detection_);
                if (!pl.valid) continue;
                if (pl.pl3d_m < best_pl) {
                  second_pl = best_pl;
                  best_pl = pl.pl3d_m;
                  best_a = members[a];
                  best_b = members[bb];
                } else {
                  second_pl = std::min(second_pl, pl.pl3d_m);
                }
              }
            }
            std::copy(saved.begin(), saved.end(), w.active.begin());
            // The choice must be clear: the only passing candidate, or one
            // whose protection level is at most half the next one's
            // (GRACE-A 11:54:26 UTC: two passing candidates, the smaller
            // PL 691 m and 36.6 m off; refused instead).
            if (best_a < kMaxSats && best_pl <= kSubsetPlMargin * second_pl) {
              w.active[best_a] = 0;
              w.active[best_b] = 0;
              fr.excluded += best_a == best_b ? 1 : 2;
              continue;
            }
          }
          if (refuse) {
            fr.quality = SpsQuality::kRaimFailed;
            return fr;
          }
          for (std::size_t j = 0; j < m; ++j) {
            if (grp[j]) w.active[idx[j]] = 0;
          }
          fr.excluded += gs;
          continue;
        }
        // A separable single exclusion must leave a publishable geometry too
        // (simulated 400 km day, seed 5, 18:11 GPS: G15 out, PDOP 9.5, the
        // fix 52 m off); otherwise it is refused.
        {
          std::array<Eigen::Vector3d, kMaxSats> lr;
          std::size_t nr = 0;
          for (std::size_t j = 0; j < m; ++j) {
            if (j != static_cast<std::size_t>(kk)) lr[nr++] = w.los[idx[j]];
          }
          const Dops d = computeDops(std::span(lr.data(), nr), w.enu);
          if (!d.valid || d.pdop > kMaxGroupExclusionPdop) {
            fr.quality = SpsQuality::kRaimFailed;
            return fr;
          }
        }
        w.active[idx[static_cast<std::size_t>(kk)]] = 0;
        ++fr.excluded;
        continue;
      }
      double worst = -1.0;
      std::size_t wi = idx[0];
      for (std::size_t j = 0; j < m; ++j) {
        const double v = std::abs(w.resid[idx[j]]) / (sg[j] * std::sqrt(std::max(1.0 - h[j], 1e-6)));
        if (v > worst) {
          worst = v;
          wi = idx[j];
        }
      }
      w.active[wi] = 0;
      ++fr.excluded;
    }
  };

  FixResult fr;
  if (n_usable >= 4) {
    const bool atmo = receiver_ == ReceiverClass::kGround;
    fr = fixWithFde(have_prior ? r_prior : Eigen::Vector3d::Zero(), have_prior ? b_prior : 0.0, atmo);
    if (fr.ok && receiver_ == ReceiverClass::kAuto) {
      // Receiver class from the first fix's height (configuration overrides).
      const double h = itrfToGeodetic(fr.r).height_m;
      receiver_ = h > opt_.space_altitude_m ? ReceiverClass::kSpace : ReceiverClass::kGround;
      if (receiver_ == ReceiverClass::kGround) fr = fixWithFde(fr.r, fr.b, true);
      else fr = fixWithFde(fr.r, fr.b, false);  // the space mask (if any) now applies
    }
  }
  out.receiver = receiver_;
  out.iterations = fr.iterations;
  out.converged = fr.ok;
  const double rn = fr.r.norm();
  bool weak_geometry = false;
  if (fr.ok) {
    std::array<Eigen::Vector3d, kMaxSats> l;
    std::size_t k = 0;
    for (std::size_t i = 0; i < w.n; ++i) {
      if (w.active[i]) l[k++] = w.los[i];
    }
    out.dops = computeDops(std::span(l.data(), k), w.geo_valid ? w.enu : enuRotation(fr.r));
    weak_geometry = !out.dops.valid || out.dops.gdop > opt_.max_gdop;
    out.weak_geometry = weak_geometry;
  }
  if (!fr.ok || weak_geometry || rn < 0.5 * kLocatedRadius || rn > 1e8) {
    for (std::size_t i = 0; i < w.n; ++i) {
      SpsSatelliteResult& res = out.sats[w.result[i]];
      if (w.usable[i]) res.status = SpsSatelliteStatus::kNotUsed;
    }
    for (std::size_t i = 0; i < w.n; ++i) sat_[static_cast<std::size_t>(out.sats[w.result[i]].sat.prn)].prev_valid = false;
    return false;
  }

  out.has_position = true;
  out.r_itrf_m = fr.r;
  out.clock_bias_m = fr.b;
  out.t_gps = epoch.t_tag - Duration::seconds(fr.b / c);
  out.quality = fr.quality;
  out.raim_statistic = fr.t;
  out.raim_threshold = fr.thr;
  out.raim_dof = fr.dof;
  out.fde_ambiguous = fr.ambiguous;
  out.ambiguous_group = fr.group;
  if (opt_.raim.enabled && fr.quality != SpsQuality::kRaimFailed) {
    std::array<Eigen::Vector4d, kMaxSats> gp;
    std::array<double, kMaxSats> sp;
    std::size_t k = 0;
    for (std::size_t i = 0; i < w.n; ++i) {
      if (!w.active[i]) continue;
      gp[k] = Eigen::Vector4d(-w.los[i].x(), -w.los[i].y(), -w.los[i].z(), 1.0);
      sp[k++] = w.sigma[i];
    }
    const RaimProtection pl = raimProtection(std::span(gp.data(), k), std::span(sp.data(), k),
                                             w.geo_valid ? w.enu : enuRotation(fr.r), detection_);
    if (pl.valid) {
      out.hpl_m = pl.hpl_m;
      out.vpl_m = pl.vpl_m;
      out.pl3d_m = pl.pl3d_m;
      out.mdb_max_m = pl.mdb_max_m;
    }
  }
  std::size_t nu = 0;
  double ss = 0.0;
  for (std::size_t i = 0; i < w.n; ++i) {
    SpsSatelliteResult& res = out.sats[w.result[i]];
    if (!w.usable[i]) continue;
    const Eigen::Vector3d le = w.enu * w.los[i];
    res.elevation_rad = std::asin(std::clamp(le.z(), -1.0, 1.0));
    res.azimuth_rad = std::atan2(le.x(), le.y());
    if (res.azimuth_rad < 0.0) res.azimuth_rad += kTwoPi;
    res.residual_m = w.resid[i];
    res.sigma_m = w.sigma[i];
    if (w.masked[i]) {
      res.status = SpsSatelliteStatus::kBelowMask;
    } else if (w.active[i]) {
      res.status = SpsSatelliteStatus::kUsed;
      ++nu;
      ss += w.resid[i] * w.resid[i];
    } else {
      res.status = SpsSatelliteStatus::kExcluded;
    }
  }
  // Exclusion memory bookkeeping (see fixWithFde).
  const bool validated = fr.quality == SpsQuality::kValidated || fr.quality == SpsQuality::kValidatedAfterExclusion;
  int excluded = 0;
  for (std::size_t i = 0; i < w.n; ++i) {
    if (!w.usable[i] || w.masked[i]) continue;
    SatState& s = sat_[static_cast<std::size_t>(out.sats[w.result[i]].sat.prn)];
    if (!w.active[i]) {
      ++excluded;
      if (!s.suspect) {
        s.suspect = true;  // newly excluded
        s.consistent_epochs = 0;
      } else if (validated && w.consistent[i]) {
        if (++s.consistent_epochs >= kReadmitEpochs) s.suspect = false;
      } else {
        s.consistent_epochs = 0;
      }
    } else if (s.suspect && validated) {
      // Used although suspect (too few others): the passed test vouches for it.
      if (++s.consistent_epochs >= kReadmitEpochs) s.suspect = false;
    }
  }
  out.excluded = excluded;
  out.used = static_cast<int>(nu);
  out.residual_rms_m = nu ? std::sqrt(ss / static_cast<double>(nu)) : 0.0;

  // Receiver clock jump: the clock moved far from its prediction.
  double jump_m = 0.0;
  if (have_prior && std::abs(fr.b - b_prior) > opt_.clock_jump_threshold_m) {
    jump_m = fr.b - b_prior;
    out.clock_jump = true;
    out.clock_jump_m = jump_m;
  }

  // --- 4. Velocity and clock drift.
  const bool orbital = receiver_ == ReceiverClass::kSpace;
  auto finiteDifference = [&]() {
    if (!prev_is_fix) return;
    const double dt = dt_fix - (fr.b - fix_b_m_) / c;
    out.has_velocity = true;
    out.velocity_method = VelocityMethod::kFiniteDifference;
    out.v_itrf_mps = endpointVelocity(fr.r - fix_r_, dt, fix_r_, fr.r, orbital);
    out.clock_drift_mps = (fr.b - fix_b_m_ - jump_m) / dt_fix;
  };
  if (velocity_ == VelocityMethod::kCarrierPhase && prev_is_fix) {
    std::array<TdcpObservation, kMaxSats> tobs;
    std::array<std::uint8_t, kMaxSats> act;
    std::array<double, kMaxSats> vres;
    std::size_t m = 0;
    for (std::size_t i = 0; i < w.n; ++i) {
      if (!w.usable[i] || w.masked[i] || std::isnan(w.tdcp_phase[i])) continue;
      const SpsSatelliteResult& res = out.sats[w.result[i]];
      const SatState& s = sat_[static_cast<std::size_t>(res.sat.prn)];
      if (!s.prev_valid || !w.seen_last[i] || res.arc_breaks != 0) continue;
      TdcpObservation& t = tobs[m];
      t.r_sat_prev_itrf_m = s.prev_r_sat;
      t.r_sat_itrf_m = w.r_sat[i];
      t.dphase_m = w.tdcp_phase[i] - s.prev_phase_m;
      t.dsat_clock_m = c * w.ob[i].sat_clock_s - s.prev_sat_clock_m;
      t.sigma_m = opt_.tdcp_sigma_m;
      act[m] = 1;
      ++m;
    }
    if (m >= 4) {
      const VelocityFit vf = estimateTdcp(std::span(tobs.data(), m), fix_r_, fr.r, opt_.raim, thresholds_,
                                          std::span(act.data(), m), std::span(vres.data(), m));
      if (vf.ok) {
        const double dt = dt_fix - vf.clock_m / c;
        out.has_velocity = true;
        out.velocity_method = VelocityMethod::kCarrierPhase;
        out.v_itrf_mps = endpointVelocity(vf.r_m - fix_r_, dt, fix_r_, vf.r_m, orbital);
        double db = vf.clock_m;
        if (std::abs(db - fix_drift_mps_ * dt_fix) > opt_.clock_jump_threshold_m) db -= jump_m;
        out.clock_drift_mps = db / dt_fix;
        out.velocity_used = vf.fde.used;
        out.velocity_excluded = vf.fde.excluded;
        out.velocity_rms = vf.fde.rms_m;
      }
    }
    if (!out.has_velocity) finiteDifference();
  } else if (velocity_ == VelocityMethod::kDoppler) {
    std::array<DopplerObservation, kMaxSats> dobs;
    std::array<std::uint8_t, kMaxSats> act;
    std::array<double, kMaxSats> vres;
    std::size_t m = 0;
    for (std::size_t i = 0; i < w.n; ++i) {
      if (!w.active[i]) continue;
      const SpsSatelliteResult& res = out.sats[w.result[i]];
      const SpsSatelliteObs* o = nullptr;
      for (const SpsSatelliteObs& x : epoch.sats) {
        if (x.sat == res.sat) o = &x;
      }
      if (!o || !SpsSatelliteObs::has(o->d1_hz)) continue;
      DopplerObservation& d = dobs[m];
      d.r_sat_itrf_m = w.r_sat[i];
      d.v_sat_itrf_mps = rotateForSignalFlight(w.ob[i].v_itrf_mps, w.tau[i] - w.ob[i].flight_time_s, gps::kOmegaEarth);
      d.range_rate_mps = -kLambda1 * o->d1_hz;
      d.sat_clock_drift_mps = c * w.ob[i].sat_clock_drift_sps;
      d.sigma_mps = opt_.doppler_sigma_mps;
      act[m] = 1;
      ++m;
    }
    if (m >= 4) {
      const VelocityFit vf = estimateVelocityDoppler(std::span(dobs.data(), m), fr.r, fix_has_v_ ? fix_v_ : Eigen::Vector3d::Zero(),
                                                     opt_.raim, thresholds_, std::span(act.data(), m),
                                                     std::span(vres.data(), m));
      if (vf.ok) {
        out.has_velocity = true;
        out.velocity_method = VelocityMethod::kDoppler;
        out.v_itrf_mps = vf.v_mps;
        out.clock_drift_mps = vf.clock_m;
        out.velocity_used = vf.fde.used;
        out.velocity_excluded = vf.fde.excluded;
        out.velocity_rms = vf.fde.rms_m;
      }
    }
    if (!out.has_velocity) finiteDifference();
  } else if (velocity_ == VelocityMethod::kFiniteDifference) {
    finiteDifference();
  }

  // --- 5. Keep what the next epoch's TDCP needs.
  for (std::size_t i = 0; i < w.n; ++i) {
    const SpsSatelliteResult& res = out.sats[w.result[i]];
    SatState& s = sat_[static_cast<std::size_t>(res.sat.prn)];
    s.prev_valid = w.usable[i] && !std::isnan(w.tdcp_phase[i]);
    if (!s.prev_valid) continue;
    s.prev_phase_m = w.tdcp_phase[i];
    s.prev_sat_clock_m = c * w.ob[i].sat_clock_s;
    const Eigen::Vector3d d = w.r_sat[i];
    s.prev_r_sat = d;
  }
  return true;
}

}  // namespace ogns
