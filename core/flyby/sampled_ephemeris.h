#pragma once
// An ItrfEphemeris over time-tagged ITRF samples: a truth orbit (SP3,
// GNV1B, truth CSV) or the states of an OD run (RDEKF output at 1 s).
//
// Interpolation is core/gnss/precise_orbit.h's interpolateOrbit (Lagrange by
// Neville, `order` + 1 samples centred on t, never extrapolated, refused
// across gaps); velocities come from the interpolated velocity samples when
// every sample of the window has one, else from the derivative of the
// position polynomial. Choose the order for the source:
//  * SP3/GNV1B truth (60 s / 10 s, smooth): 9 (the default, ~mm at 60 s);
//  * OD output at 1 s: a filter's states jump a little at each measurement
//    update, and a high-degree polynomial through a jump rings, so use a
//    low order (3: cubic through four 1 s samples).
//
// Radius bounds for the exact predictor's screening: the extremes of the
// sample radii widened by the most the radius can bulge between two
// samples, 0.5 * 10 m/s^2 * (h/2)^2 for the largest spacing h (|d2r/dt2| is
// far below 10 m/s^2 for any orbit above 100 km), plus 1 km.

#include <string>
#include <vector>

#include "core/flyby/ephemeris.h"
#include "core/gnss/precise_orbit.h"

namespace ogns {

class SampledEphemeris final : public ItrfEphemeris {
 public:
  // Samples must be sorted by time (strictly increasing) and at least
  // options.order + 1 of them: Error(kInvalidArgument) otherwise. `name`
  // appears in error messages ("truth L09", "rdekf run"). The nominal
  // interval (0 = the smallest spacing) sets the gap limit through
  // options.max_gap_intervals / max_gap_s (precise_orbit.h).
  SampledEphemeris(std::vector<TimedStateItrf> samples, std::string name, OrbitInterpolationOptions options = {},
                   double nominal_interval_s = 0.0);

  StateItrf stateAt(const Instant& t) const override;
  Instant begin() const override { return samples_.front().t; }
  Instant end() const override { return samples_.back().t; }
  double minRadius() const override { return r_min_; }
  double maxRadius() const override { return r_max_; }

  // Non-throwing form: kOk and `out` filled, or why not (gap, outside the span).
  EphemerisStatus interpolate(const Instant& t, StateItrf& out) const;
  const std::vector<TimedStateItrf>& samples() const { return samples_; }
  const std::string& name() const { return name_; }
  const OrbitInterpolationOptions& options() const { return options_; }

 private:
  std::vector<TimedStateItrf> samples_;
  std::string name_;
  OrbitInterpolationOptions options_;
  double nominal_interval_s_ = 0.0;
  double r_min_ = 0.0, r_max_ = 0.0;
};

}  // namespace ogns
