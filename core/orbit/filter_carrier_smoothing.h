#pragma once
// Carrier-smoothed pseudoranges (the Hatch filter; Hatch 1982, "The synergism
// of GPS code and carrier measurements"; Misra & Enge 2011, Sec. 6.1.4) as a
// measurement pre-processing step of the RDEKF.
//
// Per satellite and continuous tracking arc, with code rho_k and carrier
// phase phi_k of the same signal combination (metres, ambiguous):
//   mean_k = mean_k-1 + ((rho_k - phi_k) - mean_k-1) / n_k,  n_k = min(k, N)
//   rho~_k = phi_k + mean_k,      sigma~_k = max(sigma / sqrt(n_k), sigma_floor)
// i.e. the code is averaged over the last ~N epochs while the phase carries
// the geometry. For the ionosphere-free combination the phase and code see
// the same (zero) first-order ionosphere: no divergence. For single-frequency
// C1 the ionosphere moves code and phase in opposite directions, so the
// smoothed code drifts by ~2 dI over the window (code-carrier divergence):
// keep the window short there.
// An arc restarts (n = 1) on a loss-of-lock flag, a gap longer than
// `max_gap_s`, a jump of rho - phi away from its running mean by more than
// `slip_threshold_m` (an undetected cycle slip or a code outlier), a jump of
// the geometry-free phase L1 - L2 by more than `gf_slip_threshold_m` between
// consecutive epochs (dual-frequency only; catches small slips that the code
// test cannot see), or when the receiver stops tracking (reset()).
// The floor sigma stands for what smoothing cannot remove: broadcast orbit
// and clock errors (SISRE ~0.7 m on 2007-03-21, bench/RESULTS.md) and
// multipath correlated over the window.

#include <vector>

#include "core/gnss/satellite_id.h"
#include "core/orbit/rdekf.h"
#include "core/time/instant.h"

namespace ogns::orbit {

struct CarrierSmoothingConfig {
  double window_s = 300.0;           // N = window / epoch interval (the averaging length) [s]
  double max_gap_s = 15.0;           // longer gap: new arc (1.5 x the 10 s interval) [s]
  double slip_threshold_m = 15.0;    // |(rho - phi) - mean| beyond this: new arc [m]
  double gf_slip_threshold_m = 0.3;  // geometry-free phase jump between epochs: new arc [m]
  double sigma_raw_m = 0.0;          // sigma of the raw code [m] (0: RdekfConfig::sigma_pseudorange_m)
  double sigma_floor_m = 1.0;        // smallest sigma given to a smoothed code [m]
};

struct CarrierSmoothingStats {
  long long smoothed = 0;      // pseudoranges replaced by smoothed ones (n >= 2)
  long long raw = 0;           // first epoch of an arc, or no phase
  long long arcs_started = 0;  // arc restarts of any cause
  long long slips_lli = 0;
  long long slips_code = 0;
  long long slips_gf = 0;
  long long gaps = 0;
};

class CarrierSmoother {
 public:
  explicit CarrierSmoother(CarrierSmoothingConfig config = {}, double epoch_interval_s = 10.0);

  // Replaces the pseudoranges of `epoch` (time-ordered calls) by smoothed
  // ones and sets their sigma_m. Observations without phase pass unchanged.
  void apply(MeasurementEpoch& epoch);
  // The receiver stopped tracking: every arc ends.
  void reset();

  const CarrierSmoothingConfig& config() const { return config_; }
  const CarrierSmoothingStats& stats() const { return stats_; }

 private:
  struct Arc {
    bool active = false;
    Instant last_t;
    double mean_m = 0.0;   // running mean of rho - phi
    double last_gf_m = 0.0;
    int n = 0;
  };
  CarrierSmoothingConfig config_;
  int n_max_ = 30;
  std::vector<Arc> arcs_;  // by SatelliteId::index()
  CarrierSmoothingStats stats_;
};

}  // namespace ogns::orbit
