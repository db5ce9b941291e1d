#pragma once
// The simulated satellite's true orbit: Cowell integration with the richest
// force model of core/orbit by the Dormand-Prince RK8(7) integrator, sampled
// on a fixed grid, with quintic Hermite interpolation between the samples.
//
// Force model (truthForceModel): JGM-3 20x20 geopotential (Tapley et al.
// 1996), drag with the spacecraft's B = C_D A / m in the Vallado
// exponential atmosphere (co-rotating), Sun and Moon point masses, and solar
// radiation pressure (cannonball, cylindrical shadow) — every term
// core/orbit/force_model.h offers. The Sun/Moon positions come from the
// low-precision series (error < 1e-8 m/s^2 in the acceleration, see
// core/orbit/sun_moon_ephemeris.h), which keeps a simulated day at a
// fraction of a second. Integrator tolerances: relative 1e-13, absolute
// 1e-9 per step (orbit::Dp87Options), steps landing on every sample.
//
// Interpolation: between samples k and k+1 (step h) the quintic Hermite
// polynomial through position, velocity and acceleration at both ends
// (the acceleration from the same force model at the sample). Its error is
// h^6 / 46080 |r^(6)|, i.e. ~1e-5 m at h = 60 s for a LEO (|r^(6)| ~
// n^6 r), so the receiver-time positions the observation simulator needs
// are as exact as the samples.

#include <functional>
#include <vector>

#include "core/flyby/ephemeris.h"
#include "core/orbit/arc_frame.h"
#include "core/orbit/force_model.h"
#include "core/orbit/runge_kutta.h"
#include "core/sim/orbit_design.h"

namespace ogns::sim {

struct TruthSample {
  double tau_s = 0.0;                                    // [s] since the frame epoch
  StateEci s{};                                          // [m], [m/s]
  Eigen::Vector3d a_eci_mps2 = Eigen::Vector3d::Zero();  // acceleration of the model [m/s^2]
};

// JGM-3 20x20 + drag + Sun/Moon + SRP for this spacecraft.
orbit::ForceModelConfig truthForceModel(const SpacecraftModel& sc);

struct TruthOrbitOptions {
  double step_s = 30.0;        // sample spacing [s]
  orbit::Dp87Options dp87{};   // integrator tolerances
};

class TruthOrbit final : public ItrfEphemeris {
 public:
  TruthOrbit() = default;
  TruthOrbit(orbit::ArcFrame frame, std::vector<TruthSample> samples, std::string force_model_name);

  const orbit::ArcFrame& frame() const { return frame_; }
  const std::vector<TruthSample>& samples() const { return samples_; }
  const std::string& forceModelName() const { return force_model_; }
  orbit::IntegrationStats& stats() { return stats_; }
  const orbit::IntegrationStats& stats() const { return stats_; }

  // Interpolated Eci state at tau [s since frame().epoch()]. Throws
  // Error(kOutOfRange) outside the samples.
  StateEci eciAt(double tau_s) const;
  // ITRF state (Earth-fixed velocity) at t.
  StateItrf itrfAt(const Instant& t) const { return frame_.toItrf(frame_.tau(t), eciAt(frame_.tau(t))); }

  // ItrfEphemeris (for the flyby predictors).
  StateItrf stateAt(const Instant& t) const override { return itrfAt(t); }
  Instant begin() const override;
  Instant end() const override;
  double minRadius() const override { return r_min_; }
  double maxRadius() const override { return r_max_; }

 private:
  orbit::ArcFrame frame_;
  std::vector<TruthSample> samples_;
  std::string force_model_;
  orbit::IntegrationStats stats_{};
  double r_min_ = 0.0, r_max_ = 0.0;
};

// Integrates from the state s0 at tau0 (the element epoch; any side of the
// span) and samples [tau_start, tau_stop] every options.step_s (the last
// sample at or after tau_stop). `progress` (optional) gets the fraction done.
// Throws Error(kInvalidArgument) for an empty span or a non-positive step,
// Error(kNumerical) when the integration fails (re-entry: the orbit decays
// below 100 km).
TruthOrbit integrateTruthOrbit(const orbit::ForceModel& model, const StateEci& s0, double tau0, double tau_start,
                               double tau_stop, const TruthOrbitOptions& options = {},
                               const std::function<void(double)>& progress = {});

}  // namespace ogns::sim
