#pragma once
// Least-squares fit of SGP4 mean elements (with B*) to Earth-fixed position
// (and optionally velocity) samples: SPS fixes, OD states, a truth orbit.
// This is how ogns makes a TLE for a satellite that has no NORAD element set
// (the GRACE-A day of 2007-03-21) or refreshes one from its own GPS data.
//
// Model: SGP4 (core/sgp4, WGS-72, improved mode) in TEME; the samples are
// moved once from ITRF to TEME with core/frames/teme.h at their own instants
// (Vallado et al. 2006: r_teme = Rz(-GMST82) W^T r_itrf). Unknowns, at a
// fixed epoch, in equinoctial form so that neither e -> 0 nor i -> 0 is
// singular (Broucke & Cefola 1972; Vallado, Fundamentals 4th ed. §2.4.3):
//   p = [n, e cos(w + O), e sin(w + O), tan(i/2) cos O, tan(i/2) sin O,
//        M + w + O, B*]
// (n in rev/day, angles in deg, B* in 1/Earth radii), B* optional.
//
// Start (robust, no a priori elements needed):
//   1. the osculating state at the sample nearest the epoch, velocity from a
//      Lagrange polynomial through up to 8 neighbouring samples when the
//      samples carry none (core/gnss/lagrange.h);
//   2. its osculating elements inverted into SGP4 mean elements at that
//      instant by fixed-point iteration, p <- p + (osc(target) -
//      osc(SGP4(p, 0))), to < 1 mm (the usual start of a TLE differential
//      correction; Vallado & Crawford, "SGP4 Orbit Determination",
//      AIAA 2008-6770);
//   3. moved to the requested epoch by SGP4 and inverted again there.
// Differential correction: Levenberg-Marquardt on the weighted residuals
// (position sigma, velocity sigma, optional prior on B*) with central-
// difference partials of SGP4 (as Vallado & Crawford 2008 do),
// until the relative cost change is below 1e-10 or the step is negligible.
// Outliers: after convergence, samples whose 3D position residual exceeds
// `outlier_k` times the RMS of the samples in use (and `outlier_floor_m`)
// are excluded and the fit is repeated, at most `max_outlier_rounds` times;
// every excluded sample is counted and flagged.
// Pure: no I/O; the caller reads the samples and writes the TLE / OMM
// (ingest::formatTle, ingest::writeOmm*).

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "core/sgp4/mean_elements.h"
#include "core/time/earth_orientation.h"
#include "core/time/instant.h"

namespace ogns::orbit {

struct TleFitSample {
  Instant t;
  Eigen::Vector3d r_itrf_m = Eigen::Vector3d::Zero();  // [m]
  std::optional<Eigen::Vector3d> v_itrf_mps;           // Earth-fixed velocity [m/s], optional
};

struct TleFitOptions {
  // Epoch of the elements; default: the last sample's time. It is rounded to
  // the TLE's epoch resolution (1e-8 day = 0.864 ms) so the TLE text carries it exactly.
  std::optional<Instant> epoch;
  bool fit_bstar = true;
  double bstar_initial = 0.0;      // start (and fixed value when !fit_bstar) [1/Earth radii]
  double bstar_prior_sigma = 0.0;  // > 0: pseudo-observation B* = bstar_initial with this sigma
  bool use_velocity = true;        // use sample velocities when present
  double sigma_position_m = 10.0;  // weights (only their ratio matters without a prior)
  double sigma_velocity_mps = 0.1;
  int max_iterations = 30;
  double outlier_k = 4.0;         // 0 = no rejection
  double outlier_floor_m = 50.0;  // never reject a sample closer than this [m]
  int max_outlier_rounds = 5;
  EarthOrientation eop;  // for ITRF -> TEME (zeros: UT1 = UTC)
  // Identity fields copied into the result (catalog number, names, designator, ...).
  sgp4::MeanElements identity;
};

// Post-fit residual statistics of an element set against samples.
struct TleFitResiduals {
  std::size_t used = 0;         // samples in the statistics
  double rms_position_m = 0.0;  // 3D
  double max_position_m = 0.0;
  double rms_radial_m = 0.0, rms_along_m = 0.0, rms_cross_m = 0.0;  // RTN of the SGP4 state
  double rms_velocity_mps = 0.0;                                    // 3D, over the samples with velocity (0 when none)
  std::size_t with_velocity = 0;
};

struct TleFitResult {
  sgp4::MeanElements elements;              // full precision (as an OMM carries them)
  TleFitResiduals residuals;                // over the samples kept
  std::vector<double> position_residual_m;  // per sample, 3D [m]
  std::vector<bool> rejected;               // per sample: excluded as an outlier
  std::size_t rejected_count = 0;
  int iterations = 0;
  int outlier_rounds = 0;
  bool converged = false;
  // 1-sigma of the estimated parameters from the scaled covariance.
  double sigma_bstar = 0.0;  // [1/Earth radii]
  double sigma_mean_motion_rev_per_day = 0.0;
  Instant first, last;           // span of the samples
  std::string describe() const;  // one line: span, samples, RMS, B*
};

// Throws Error(kInvalidArgument) for fewer than 4 samples (or unsorted
// times), Error(kNumerical) when SGP4 cannot be initialised from the start or
// the iteration fails.
TleFitResult fitTle(const std::vector<TleFitSample>& samples, const TleFitOptions& options = {});

// Residuals of any element set (e.g. the fitted one after rounding to TLE text).
TleFitResiduals tleResiduals(const sgp4::MeanElements& elements, const std::vector<TleFitSample>& samples,
                             const EarthOrientation& eop = {}, const std::vector<bool>* exclude = nullptr);

// Osculating classical elements from a TEME state (mu in m^3/s^2), for the
// start and for reports. Angles [rad]; a [m].
struct OsculatingElements {
  double a_m = 0.0, e = 0.0, i_rad = 0.0, raan_rad = 0.0, argp_rad = 0.0, mean_anomaly_rad = 0.0;
};
OsculatingElements osculatingElements(const Eigen::Vector3d& r_m, const Eigen::Vector3d& v_mps, double mu);

}  // namespace ogns::orbit
