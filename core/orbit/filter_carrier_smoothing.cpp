#include "core/orbit/filter_carrier_smoothing.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace ogns::orbit {

CarrierSmoother::CarrierSmoother(CarrierSmoothingConfig config, double epoch_interval_s)
    : config_(config), arcs_(static_cast<std::size_t>(SatelliteId::kIndexCount)) {
  if (!(config_.window_s > 0.0) || !(epoch_interval_s > 0.0) || !(config_.sigma_floor_m >= 0.0) ||
      !(config_.max_gap_s > 0.0)) {
    throw Error(ErrorCode::kInvalidArgument,
                "carrier smoothing: window, epoch interval and gap limit must be > 0, the sigma floor >= 0",
                ErrorContext{"", 0, 0, "carrier_smoothing", "> 0", std::to_string(config_.window_s)});
  }
  n_max_ = std::max(1, static_cast<int>(std::lround(config_.window_s / epoch_interval_s)));
}

void CarrierSmoother::reset() {
  for (Arc& a : arcs_) a.active = false;
}

void CarrierSmoother::apply(MeasurementEpoch& epoch) {
  for (PseudorangeObservation& o : epoch.pseudoranges) {
    if (!std::isfinite(o.phase_m)) {
      ++stats_.raw;
      continue;
    }
    Arc& a = arcs_[static_cast<std::size_t>(o.sat.index())];
    const double cmp = o.pseudorange_m - o.phase_m;
    bool restart = !a.active;
    if (a.active) {
      if (o.phase_slip) {
        restart = true;
        ++stats_.slips_lli;
      } else if ((epoch.t - a.last_t).toSeconds() > config_.max_gap_s) {
        restart = true;
        ++stats_.gaps;
      } else if (std::abs(cmp - a.mean_m) > config_.slip_threshold_m) {
        restart = true;
        ++stats_.slips_code;
      } else if (std::isfinite(o.geometry_free_phase_m) &&
                 std::abs(o.geometry_free_phase_m - a.last_gf_m) > config_.gf_slip_threshold_m) {
        restart = true;
        ++stats_.slips_gf;
      }
    }
    if (restart) {
      a.active = true;
      a.n = 1;
      a.mean_m = cmp;
      ++stats_.arcs_started;
    } else {
      a.n = std::min(a.n + 1, n_max_);
      a.mean_m += (cmp - a.mean_m) / a.n;
    }
    a.last_t = epoch.t;
    a.last_gf_m = o.geometry_free_phase_m;
    if (a.n >= 2) {
      o.pseudorange_m = o.phase_m + a.mean_m;
      const double raw = o.sigma_m > 0.0 ? o.sigma_m : config_.sigma_raw_m;
      if (raw > 0.0) o.sigma_m = std::max(raw / std::sqrt(static_cast<double>(a.n)), config_.sigma_floor_m);
      ++stats_.smoothed;
    } else {
      ++stats_.raw;
    }
  }
}

}  // namespace ogns::orbit
