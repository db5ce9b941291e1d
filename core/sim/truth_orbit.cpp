#include "core/sim/truth_orbit.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"

namespace ogns::sim {

orbit::ForceModelConfig truthForceModel(const SpacecraftModel& sc) {
  return orbit::ForceModelConfig::sphericalHarmonics(20, 20, orbit::GravityField::kJgm3)
      .withDrag(sc.dragB())
      .withSunMoon()
      .withSrp(sc.srp_cr, sc.srpAreaOverMass());
}

TruthOrbit::TruthOrbit(orbit::ArcFrame frame, std::vector<TruthSample> samples, std::string force_model_name)
    : frame_(std::move(frame)), samples_(std::move(samples)), force_model_(std::move(force_model_name)) {
  r_min_ = std::numeric_limits<double>::infinity();
  r_max_ = 0.0;
  for (const auto& s : samples_) {
    const double r = s.s.r_m.norm();
    r_min_ = std::min(r_min_, r);
    r_max_ = std::max(r_max_, r);
  }
  // Between samples the radius can dip below the sampled extremes by at most
  // ~ v^2 h^2 / (8 r) (a chord of the orbit): 0.3 km at 60 s; 5 km of margin.
  r_min_ -= 5e3;
  r_max_ += 5e3;
}

Instant TruthOrbit::begin() const { return frame_.instant(samples_.empty() ? 0.0 : samples_.front().tau_s); }
Instant TruthOrbit::end() const { return frame_.instant(samples_.empty() ? 0.0 : samples_.back().tau_s); }

StateEci TruthOrbit::eciAt(double tau) const {
  if (samples_.size() < 2 || tau < samples_.front().tau_s - 1e-9 || tau > samples_.back().tau_s + 1e-9) {
    throw Error(ErrorCode::kOutOfRange, "the simulated orbit does not cover this time",
                {.field = "t", .expected = samples_.empty() ? std::string("an orbit")
                                                            : frame_.instant(samples_.front().tau_s).toIso8601(3) + " .. " +
                                                                  frame_.instant(samples_.back().tau_s).toIso8601(3),
                 .got = frame_.instant(tau).toIso8601(3)});
  }
  // Uniform grid: direct index, then guard against the last interval.
  const double h0 = samples_[1].tau_s - samples_[0].tau_s;
  std::size_t k = static_cast<std::size_t>(std::max(0.0, std::floor((tau - samples_.front().tau_s) / h0)));
  k = std::min(k, samples_.size() - 2);
  while (k > 0 && samples_[k].tau_s > tau) --k;
  while (k + 2 < samples_.size() && samples_[k + 1].tau_s < tau) ++k;
  const TruthSample& a = samples_[k];
  const TruthSample& b = samples_[k + 1];
  const double h = b.tau_s - a.tau_s;
  const double s = (tau - a.tau_s) / h;
  const double s2 = s * s, s3 = s2 * s, s4 = s3 * s, s5 = s4 * s;
  // Quintic Hermite basis on [0, 1] and its derivative.
  const double h0b = 1.0 - 10.0 * s3 + 15.0 * s4 - 6.0 * s5;
  const double h1b = s - 6.0 * s3 + 8.0 * s4 - 3.0 * s5;
  const double h2b = 0.5 * (s2 - 3.0 * s3 + 3.0 * s4 - s5);
  const double h3b = 0.5 * (s3 - 2.0 * s4 + s5);
  const double h4b = -4.0 * s3 + 7.0 * s4 - 3.0 * s5;
  const double h5b = 10.0 * s3 - 15.0 * s4 + 6.0 * s5;
  const double d0 = -30.0 * s2 + 60.0 * s3 - 30.0 * s4;
  const double d1 = 1.0 - 18.0 * s2 + 32.0 * s3 - 15.0 * s4;
  const double d2 = 0.5 * (2.0 * s - 9.0 * s2 + 12.0 * s3 - 5.0 * s4);
  const double d3 = 0.5 * (3.0 * s2 - 8.0 * s3 + 5.0 * s4);
  const double d4 = -12.0 * s2 + 28.0 * s3 - 15.0 * s4;
  const double d5 = 30.0 * s2 - 60.0 * s3 + 30.0 * s4;
  StateEci out;
  out.r_m = h0b * a.s.r_m + h5b * b.s.r_m + h * (h1b * a.s.v_mps + h4b * b.s.v_mps) +
            h * h * (h2b * a.a_eci_mps2 + h3b * b.a_eci_mps2);
  out.v_mps = (d0 * a.s.r_m + d5 * b.s.r_m) / h + (d1 * a.s.v_mps + d4 * b.s.v_mps) +
              h * (d2 * a.a_eci_mps2 + d3 * b.a_eci_mps2);
  return out;
}

TruthOrbit integrateTruthOrbit(const orbit::ForceModel& model, const StateEci& s0, double tau0, double tau_start,
                               double tau_stop, const TruthOrbitOptions& opt, const std::function<void(double)>& progress) {
  if (!(opt.step_s > 0.0)) {
    throw Error(ErrorCode::kInvalidArgument, "truth orbit sample step must be positive",
                {.field = "step_s", .got = std::to_string(opt.step_s)});
  }
  if (!(tau_stop > tau_start)) {
    throw Error(ErrorCode::kInvalidArgument, "truth orbit span is empty",
                {.field = "stop", .expected = "after the start"});
  }
  orbit::IntegrationStats stats;
  double h = 0.0;  // carried step size
  orbit::Vector6d y;
  y << s0.r_m, s0.v_mps;
  y = orbit::propagateDp87(model, tau0, y, tau_start, opt.dp87, &stats, &h);
  const auto n = static_cast<std::size_t>(std::ceil((tau_stop - tau_start) / opt.step_s - 1e-9)) + 1;
  std::vector<TruthSample> samples;
  samples.reserve(n);
  double tau = tau_start;
  const std::size_t report_every = std::max<std::size_t>(1, n / 100);
  for (std::size_t k = 0; k < n; ++k) {
    const double tk = tau_start + static_cast<double>(k) * opt.step_s;
    if (k > 0) {
      h = std::min(h, opt.step_s);
      y = orbit::propagateDp87(model, tau, y, tk, opt.dp87, &stats, &h);
    }
    tau = tk;
    TruthSample s;
    s.tau_s = tk;
    s.s.r_m = y.head<3>();
    s.s.v_mps = y.tail<3>();
    if (s.s.r_m.norm() < 6378137.0 + 100e3) {
      throw Error(ErrorCode::kNumerical, "the simulated orbit re-enters (below 100 km) at " +
                                             model.frame().instant(tk).toIso8601(0),
                  {.field = "orbit", .expected = "an orbit above 100 km for the whole span"});
    }
    s.a_eci_mps2 = model.acceleration(tk, s.s.r_m, s.s.v_mps);
    samples.push_back(s);
    if (progress && (k % report_every == 0 || k + 1 == n)) progress(static_cast<double>(k + 1) / static_cast<double>(n));
  }
  TruthOrbit t(model.frame(), std::move(samples), model.config().name());
  t.stats() = stats;
  return t;
}

}  // namespace ogns::sim
