#include "core/gnss/smoothing.h"

#include <algorithm>

#include "core/gnss/ionosphere.h"

namespace ogns {

const char* arcBreakName(int bit_index) {
  switch (bit_index) {
    case 0: return "new";
    case 1: return "loss_of_lock";
    case 2: return "gap";
    case 3: return "geometry_free";
    case 4: return "melbourne_wubbena";
    case 5: return "code_phase";
    case 6: return "no_phase";
  }
  return "?";
}

std::uint8_t SatelliteArc::update(double t_s, double l1_m, double l2_m, double p1_m, double p2_m, std::uint8_t lli1,
                                  std::uint8_t lli2, const ArcOptions& o) {
  if (std::isnan(l1_m)) {
    // Without L1 phase there is no arc; a later epoch with phase starts one.
    length_ = 0;
    return kArcNoPhase;
  }
  std::uint8_t breaks = 0;
  const bool dual = !std::isnan(l2_m);
  if (length_ == 0) breaks |= kArcNew;
  if (length_ > 0 && t_s - last_t_ > o.max_gap_s) breaks |= kArcGap;
  if ((lli1 & 1u) || (dual && (lli2 & 1u))) breaks |= kArcLossOfLock;

  const double gf = dual ? iono::geometryFree(l1_m, l2_m) : NAN;
  const bool have_codes = !std::isnan(p1_m) && !std::isnan(p2_m);
  const double mw = (dual && have_codes) ? iono::melbourneWubbena(l1_m, l2_m, p1_m, p2_m) / iono::kWideLaneWavelength
                                         : NAN;
  const double code = !std::isnan(p1_m) ? p1_m : p2_m;
  const double cmp = std::isnan(code) ? NAN : code - l1_m;
  if (breaks == 0 && dual) {
    if (!std::isnan(gf_[0]) && !std::isnan(gf_[1])) {
      const double pred = 2.0 * gf_[1] - gf_[0];
      if (std::abs(gf - pred) > o.gf_threshold_m) breaks |= kArcGeometryFree;
    } else if (!std::isnan(gf_[1]) && std::abs(gf - gf_[1]) > 2.0 * o.gf_threshold_m) {
      breaks |= kArcGeometryFree;  // second epoch of the arc: no slope yet, a looser bound
    }
    if (!std::isnan(mw) && mw_n_ >= 2) {
      const double sd = std::sqrt(mw_m2_ / (mw_n_ - 1));
      if (std::abs(mw - mw_mean_) > std::max(o.mw_sigmas * sd, o.mw_min_cycles)) breaks |= kArcMelbourneWubbena;
    }
  }
  if (breaks == 0 && !dual && !std::isnan(cmp) && !std::isnan(cmp_) && std::abs(cmp - cmp_) > o.code_phase_threshold_m) {
    breaks |= kArcCodePhase;
  }

  if (breaks != 0) {
    length_ = 0;
    gf_[0] = gf_[1] = NAN;
    mw_n_ = 0;
    mw_mean_ = mw_m2_ = 0.0;
  }
  ++length_;
  last_t_ = t_s;
  gf_[0] = gf_[1];
  gf_[1] = gf;
  cmp_ = cmp;
  if (!std::isnan(mw)) {  // Welford's running mean and variance
    ++mw_n_;
    const double d = mw - mw_mean_;
    mw_mean_ += d / mw_n_;
    mw_m2_ += d * (mw - mw_mean_);
  }
  return breaks;
}

void SatelliteArc::shiftPhase(double delta_m) {
  // Both phases move by the same amount: the geometry-free test is
  // unaffected; the code-minus-phase reference and the Melbourne-Wubbena
  // mean (phase part minus code part) move with it.
  cmp_ -= delta_m;
  mw_mean_ += delta_m / iono::kWideLaneWavelength;
}

void HatchFilter::restart(double code_m, double phase_m) {
  s_ = code_m;
  last_phase_ = phase_m;
  n_ = 1;
}

double HatchFilter::update(double code_m, double phase_m, int window) {
  if (n_ == 0) {
    restart(code_m, phase_m);
    return s_;
  }
  n_ = std::min(n_ + 1, std::max(window, 1));
  const double n = n_;
  s_ = code_m / n + (n - 1.0) / n * (s_ + (phase_m - last_phase_));
  last_phase_ = phase_m;
  return s_;
}

}  // namespace ogns
