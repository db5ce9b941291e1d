#pragma once
// GPS single-point positioning (SPS): thesis Algorithm 3.2 and the solver
// built around it.
//
// Thesis mode (SpsMode::kThesis) reproduces Algorithm 3.2 (Appendix A;
// section 3.3.2, Eqs. 3.3-3.6) exactly: the observables of Algorithm 3.1 on
// the L1 C/A code (core/gnss/gps_sensor_model.h, Sagnac angle from the raw
// pseudorange, Eq. 3.2 as written), every satellite with a usable
// observable, unit weights, and
//   rho_hat_i = |r_s,i - r_hat| + c b_hat                         (3.3)
//   d rho_i   = rho_hat_i - rho_i = [-1_i^T 1] [dr; c db]          (3.4)
//   d rho     = G dx                                               (3.5)
//   dx_hat    = (G^T G)^-1 G^T d rho                                (3.6)
//   r_hat -= dr_hat, b_hat -= db_hat, while |dr_hat| > 1e-3 m,
// from the previous epoch's fix (the Earth's centre and b = 0 at the first
// epoch); velocity and clock drift by finite differences of consecutive fixes.
// No integrity test (the thesis removed outliers in post-processing): every
// thesis fix is flagged kUnvalidated.
//
// Best mode (SpsMode::kBest) keeps the same measurement model and adds, per
// epoch and in real time (causal: only this and earlier epochs are used):
//  - the observable: C1, P1, P2, or the ionosphere-free P1/P2 or C1/P2
//    combination, with the group delay applied as IS-GPS-200N 20.3.3.3.3.2
//    prescribes for each (T_GD for L1, gamma T_GD for L2, none for the
//    iono-free combination; the broadcast and IGS clocks both refer to the
//    P1/P2 iono-free combination). P1-C1 differential code biases are not
//    applied (see README: no DCB file of the data's epoch is available);
//  - carrier smoothing per satellite with cycle-slip resets
//    (core/gnss/smoothing.h): iono-free code with the iono-free phase when
//    the observable is iono-free, divergence-free smoothing of single-
//    frequency code when both phases exist, a short Hatch filter otherwise;
//  - Klobuchar ionosphere (when the navigation file has coefficients) and
//    Saastamoinen troposphere for ground receivers only; nothing for space
//    receivers. The receiver class is configured or detected from the first
//    fix's height (above `space_altitude_m`: space);
//  - the Sagnac rotation with the geometric flight time, re-evaluated at
//    each iteration of the least squares (not from the raw pseudorange);
//  - weights from the elevation (sigma^2 = sigma0^2 (1/2 + 1/(2 sin^2 E)),
//    RTKLIB's form, E clamped at `min_weight_elevation_rad`) or from the
//    signal strength, divided by the smoothing length plus a floor for the
//    broadcast orbit and clock error (SISRE);
//  - the a priori state from the previous epoch (position and clock
//    propagated with the velocity and drift);
//  - receiver clock jumps: a change of the clock estimate beyond
//    `clock_jump_threshold_m` from its prediction is a jump (BlackJack
//    receivers step their clock by whole milliseconds); it is reported,
//    excluded from the clock drift, and a common jump of the codes that the
//    phases do not show (or the reverse) is absorbed by the smoothers;
//  - RAIM/FDE (core/gnss/raim.h): residual chi-square test at the stated
//    false-alarm probability, iterative exclusion of the worst satellite
//    while at least 5 remain; an epoch that cannot be validated keeps its fix
//    and says why in its quality flag, it is never dropped;
//  - DOPs, post-fit residual RMS, satellites used and excluded;
//  - velocity and clock drift from Doppler when the file has it, from
//    time-differenced carrier phase otherwise (L1, or the iono-free phase
//    when L2 exists; with its own residual test and exclusion), or from finite differences with the free-fall
//    correction (core/gnss/velocity.h), whichever is asked for.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/gnss/dop.h"
#include "core/gnss/ephemeris_source.h"
#include "core/gnss/gps_sensor_model.h"
#include "core/gnss/nav_header.h"
#include "core/gnss/raim.h"
#include "core/gnss/smoothing.h"
#include "core/gnss/sps_measurement.h"
#include "core/time/instant.h"

namespace ogns {

enum class SpsMode : std::uint8_t { kThesis, kBest };
enum class SpsObservable : std::uint8_t { kAuto, kC1, kP1, kP2, kIonoFreeP1P2, kIonoFreeC1P2 };
enum class ReceiverClass : std::uint8_t { kAuto, kSpace, kGround };
enum class SpsWeighting : std::uint8_t { kEqual, kElevation, kSnr };
// kGraphic: the iono-free code smoothed with the GRAPHIC combination
// (C1 + L1)/2 (Yunck 1993) as its carrier: ionosphere-free, but its noise is
// half the C/A code noise instead of the iono-free phase's millimetres; kept
// as a measured alternative (bench/RESULTS.md), not a default.
enum class SmoothingMode : std::uint8_t { kAuto, kNone, kHatch, kDivergenceFree, kIonoFree, kGraphic };
enum class VelocityMethod : std::uint8_t { kAuto, kNone, kFiniteDifference, kDoppler, kCarrierPhase };
// The phase TDCP differences: L1, or the iono-free L1/L2 combination (its
// noise is 3x, but the ionosphere's change over the interval goes away).
enum class TdcpPhase : std::uint8_t { kAuto, kL1, kIonoFree };

// Quality flag of an epoch.
enum class SpsQuality : std::uint8_t {
  kValidated = 0,                // residual test passed with every satellite
  kValidatedAfterExclusion = 1,  // passed after excluding one or more satellites
  kUnvalidated = 2,              // no redundancy (4 satellites) or thesis mode: not tested
  kRaimFailed = 3,               // test failed and no exclusion could fix it (fix kept, not trusted)
  kNoSolution = 4,               // fewer than 4 usable satellites, GDOP above max_gdop, or divergence
};
inline constexpr int kSpsQualityCount = 5;

const char* spsModeName(SpsMode m);
const char* spsObservableName(SpsObservable o);      // "c1", "p1", "p2", "if-p1p2", "if-c1p2"
const char* receiverClassName(ReceiverClass c);      // "space", "ground", "auto"
const char* smoothingModeName(SmoothingMode s);      // "none", "hatch", "divergence-free", "iono-free", "graphic"
const char* velocityMethodName(VelocityMethod v);    // "none", "fd", "doppler", "tdcp"
const char* spsQualityName(SpsQuality q);            // "validated", ...
const char* spsWeightingName(SpsWeighting w);
const char* tdcpPhaseName(TdcpPhase p);              // "auto", "l1", "iono-free"

struct SpsOptions {
  SpsMode mode = SpsMode::kBest;
  SpsObservable observable = SpsObservable::kAuto;  // auto: iono-free P1/P2 when both exist, else C1, else P1
  ReceiverClass receiver = ReceiverClass::kAuto;
  double space_altitude_m = 100e3;  // auto detection: first fix above this height = space receiver
  SpsWeighting weighting = SpsWeighting::kElevation;
  double sigma_code_m = 0.0;       // zenith code noise of the observable [m]; 0 = per observable default
  double sigma_floor_m = 1.0;      // broadcast orbit+clock error added in quadrature [m] (SISRE ~1 m)
  double min_weight_elevation_rad = 0.0872664626;  // 5 deg: below it the sigma grows linearly (x2 at 0 deg)
  SmoothingMode smoothing = SmoothingMode::kAuto;
  int smoothing_window = 0;        // epochs; 0 = default (Hatch 10, divergence-free / iono-free 360)
  ArcOptions arcs;
  VelocityMethod velocity = VelocityMethod::kAuto;  // auto: Doppler if present, else carrier phase, else fd
  TdcpPhase tdcp_phase = TdcpPhase::kAuto;  // auto: iono-free when L2 exists (GRACE-A: 3.4 vs 4.8 mm/s), else L1
  double tdcp_sigma_m = 0.02;      // a priori sigma of one time-differenced phase [m]
  double doppler_sigma_mps = 0.1;  // a priori sigma of one Doppler range rate [m/s]
  double max_velocity_gap_s = 30.0;  // no TDCP / finite difference across longer gaps [s]
  double elevation_mask_ground_rad = 0.1745329252;  // 10 deg
  double elevation_mask_space_rad = -1.5707963268;  // none: a LEO sees satellites below its horizon
  RaimOptions raim;
  bool exclusion_memory = true;    // satellites excluded once stay out until consistent for 3 epochs
  bool apply_klobuchar = true;     // ground receivers, single frequency, when coefficients are given
  bool apply_troposphere = true;   // ground receivers
  double convergence_m = 1e-4;     // best mode: |dr| to stop iterating [m] (thesis: 1e-3)
  int max_iterations = 15;
  double clock_jump_threshold_m = 1e4;  // |b - b_predicted| beyond this is a receiver clock jump [m]
  double max_gdop = 30.0;          // weaker geometries give no fix (kNoSolution, weak_geometry set; RTKLIB's default)
};

enum class SpsSatelliteStatus : std::uint8_t {
  kUsed,
  kExcluded,       // removed by FDE
  kBelowMask,      // below the elevation mask
  kNoEphemeris,    // the ephemeris source cannot give it (see eph_status)
  kNoObservable,   // the chosen observable is missing at this epoch
  kBadMeasurement, // pseudorange outside 1e6..1e8 m or not finite
  kNotUsed,        // the epoch has no solution
};
const char* spsSatelliteStatusName(SpsSatelliteStatus s);

struct SpsSatelliteResult {
  SatelliteId sat{};
  SpsSatelliteStatus status = SpsSatelliteStatus::kNotUsed;
  EphemerisStatus eph_status = EphemerisStatus::kOk;
  double elevation_rad = 0.0;  // seen from the fix, local geodetic horizon [rad]
  double azimuth_rad = 0.0;
  double residual_m = 0.0;     // post-fit residual observed - computed [m]
  double sigma_m = 0.0;        // a priori sigma used [m]
  int smoothing_count = 0;     // Hatch filter length behind this pseudorange (0 = raw)
  std::uint8_t arc_breaks = 0; // ArcBreak bits at this epoch
};

struct SpsSolution {
  Instant t_tag{};          // receiver time tag
  Instant t_gps{};          // GPS time of the fix: t_tag - b / c
  bool has_position = false;
  Eigen::Vector3d r_itrf_m = Eigen::Vector3d::Zero();
  double clock_bias_m = 0.0;  // c b [m]
  bool has_velocity = false;
  Eigen::Vector3d v_itrf_mps = Eigen::Vector3d::Zero();
  double clock_drift_mps = 0.0;  // c db/dt [m/s]
  VelocityMethod velocity_method = VelocityMethod::kNone;
  int velocity_used = 0, velocity_excluded = 0;
  double velocity_rms = 0.0;     // post-fit residual RMS of the velocity fit (m for TDCP, m/s for Doppler)
  int tracked = 0;               // GPS satellites in the epoch
  int used = 0;
  int excluded = 0;              // by FDE
  std::vector<SpsSatelliteResult> sats;
  Dops dops;
  double residual_rms_m = 0.0;
  double raim_statistic = 0.0, raim_threshold = 0.0;
  int raim_dof = 0;
  SpsQuality quality = SpsQuality::kNoSolution;
  int iterations = 0;
  bool converged = false;
  ReceiverClass receiver = ReceiverClass::kAuto;  // class used for this epoch
  bool clock_jump = false;
  double clock_jump_m = 0.0;     // size of the detected receiver clock jump [m]
  bool weak_geometry = false;    // a fix was computed but its GDOP exceeds max_gdop: not published
  // Integrity of the published fix (core/gnss/raim.h raimProtection, at
  // SpsOptions::raim's P_fa, P_md and fault-free risk): horizontal (local
  // geodetic axes), vertical and 3-D protection levels [m]. NaN when no fault
  // can be bounded: no redundancy (4 satellites), RAIM off, thesis mode, or a
  // failed test (kRaimFailed).
  double hpl_m = std::numeric_limits<double>::quiet_NaN();
  double vpl_m = std::numeric_limits<double>::quiet_NaN();
  double pl3d_m = std::numeric_limits<double>::quiet_NaN();
  double mdb_max_m = std::numeric_limits<double>::quiet_NaN();  // largest minimal detectable bias [m]
  // FDE met single-fault hypotheses it could not separate (raim.h
  // separabilityGroup): the group was excluded together when enough
  // satellites stayed to test the rest, otherwise the exclusion was refused
  // and the fix flagged kRaimFailed. `ambiguous_group`: satellites in the
  // largest such group.
  bool fde_ambiguous = false;
  int ambiguous_group = 0;
};

struct SpsStats {
  std::int64_t epochs = 0;             // epochs offered (with observations)
  std::int64_t event_epochs = 0;       // event records (no observations), passed through
  std::int64_t with_position = 0;
  std::array<std::int64_t, kSpsQualityCount> by_quality{};
  std::int64_t exclusions = 0;         // satellites excluded by FDE, all epochs
  std::int64_t ambiguous_epochs = 0;   // epochs whose FDE met inseparable hypotheses (SpsSolution::fde_ambiguous)
  std::int64_t clock_jumps = 0;        // receiver clock jumps (clock estimate)
  std::int64_t code_phase_jumps = 0;   // common code-vs-phase jumps absorbed by the smoothers
  std::array<std::int64_t, kArcBreakKinds> arc_breaks{};  // by ArcBreak bit
  std::array<std::int64_t, 5> velocity_by_method{};       // by VelocityMethod
  std::int64_t velocity_exclusions = 0;
  std::int64_t no_ephemeris = 0;       // satellite-epochs without ephemeris
  std::int64_t no_observable = 0;      // satellite-epochs without the chosen observable
  std::int64_t below_mask = 0;
};

// Algorithm 3.2's iteration (Eqs. 3.3-3.6) on given observables, from the a
// priori (r0, c b0). Stops when |dr| <= tol_m or after max_iterations.
struct ThesisFix {
  Eigen::Vector3d r_itrf_m = Eigen::Vector3d::Zero();
  double clock_bias_m = 0.0;
  int iterations = 0;
  bool converged = false;
};
ThesisFix solveThesisLeastSquares(std::span<const GpsObservable> obs, const Eigen::Vector3d& r0_itrf_m,
                                  double clock_bias0_m, double tol_m = 1e-3, int max_iterations = 20);

class SpsSolver {
 public:
  // `availability` (from SpsMeasurementExtractor) resolves the kAuto choices;
  // `klobuchar` holds the navigation file's coefficients when it has them.
  // Throws Error(kInvalidArgument) when an explicit choice is impossible
  // (e.g. --observable if-p1p2 on a file without P2), naming what exists.
  SpsSolver(const EphemerisSource& ephemeris, const SpsOptions& options, const SpsAvailability& availability,
            std::optional<KlobucharCoefficients> klobuchar = std::nullopt);
  ~SpsSolver();
  SpsSolver(SpsSolver&&) noexcept;

  // Processes the next epoch (epochs in time order). Always fills `out`
  // (also for epochs without a fix: quality kNoSolution and the satellites'
  // reasons). Returns out.has_position.
  bool solve(const SpsEpoch& epoch, SpsSolution& out);

  const SpsStats& stats() const { return stats_; }
  const SpsOptions& options() const { return opt_; }
  SpsObservable observable() const { return observable_; }
  SmoothingMode smoothing() const { return smoothing_; }
  int smoothingWindow() const { return window_; }
  VelocityMethod velocityMethod() const { return velocity_; }
  TdcpPhase tdcpPhase() const { return tdcp_phase_; }
  ReceiverClass receiverClass() const { return receiver_; }
  double sigmaCode() const { return sigma_code_; }
  // Forgets every per-satellite and per-epoch state (arcs, smoothers, a priori).
  void reset();

  // The exclusion memory: GPS satellites excluded by FDE at an earlier epoch
  // and not yet readmitted. A caller that runs a new solver per receiver
  // window (core/ogns/rdekf_fine_navigator.h) carries them over with
  // markSuspect: such satellites are held out like any other suspect and
  // readmitted after 3 consecutive epochs consistent with the fix of the
  // others. Non-GPS or out-of-range PRNs are ignored.
  std::vector<SatelliteId> suspects() const;
  void markSuspect(std::span<const SatelliteId> sats);

 private:
  struct SatState {
    SatelliteArc arc;
    HatchFilter hatch;
    std::int64_t last_epoch = -10;  // index of the last epoch this satellite was seen in
    bool suspect = false;           // excluded by FDE and not yet readmitted
    int consistent_epochs = 0;      // consecutive epochs a suspect satellite agreed with the fix
    bool prev_valid = false;        // the fields below hold the satellite's data of epoch last_epoch
    double prev_phase_m = 0.0;      // phase used by TDCP [m]
    double prev_sat_clock_m = 0.0;  // c b_s [m]
    Eigen::Vector3d prev_r_sat = Eigen::Vector3d::Zero();  // satellite position, axes of that fix [m]
  };
  struct Work;  // per-epoch scratch (fixed capacity, allocated once)

  bool solveThesis(const SpsEpoch& epoch, SpsSolution& out);
  bool solveBest(const SpsEpoch& epoch, SpsSolution& out);
  double codeOf(const SpsSatelliteObs& o) const;
  double smoothingPhaseOf(double l1_m, double l2_m, double c1_m) const;
  double tdcpPhaseOf(double l1_m, double l2_m) const;
  GpsSignal signal() const;
  void finishEpoch(const SpsEpoch& epoch, SpsSolution& out);

  const EphemerisSource& eph_;
  SpsOptions opt_;
  SpsAvailability avail_;
  std::optional<KlobucharCoefficients> klobuchar_;
  SpsObservable observable_ = SpsObservable::kC1;
  SmoothingMode smoothing_ = SmoothingMode::kNone;
  int window_ = 1;
  VelocityMethod velocity_ = VelocityMethod::kNone;
  TdcpPhase tdcp_phase_ = TdcpPhase::kL1;
  ReceiverClass receiver_ = ReceiverClass::kAuto;
  double sigma_code_ = 1.0;
  ChiSquareThresholds thresholds_;
  RaimDetectionTable detection_;
  SpsStats stats_;
  std::array<SatState, 33> sat_{};  // GPS PRN 1..32
  std::int64_t epoch_index_ = 0;    // index of the epoch being solved
  // The last fix.
  bool have_fix_ = false;
  std::int64_t fix_epoch_ = -10;
  Instant fix_t_tag_{};
  Eigen::Vector3d fix_r_ = Eigen::Vector3d::Zero();
  double fix_b_m_ = 0.0;
  bool fix_has_v_ = false;
  Eigen::Vector3d fix_v_ = Eigen::Vector3d::Zero();
  double fix_drift_mps_ = 0.0;
  std::unique_ptr<Work> work_;
};

}  // namespace ogns
