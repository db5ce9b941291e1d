#pragma once
// SGP4 from a TLE/OMM element set as an ItrfEphemeris, for the flyby
// predictors and the OGNS coarse navigator.
//
//   TEME state: core/sgp4 (Vallado et al. 2006), WGS-72, improved mode;
//   ITRF: core/frames/teme.h (Vallado et al. 2006 / Fundamentals Ex. 3-15):
//     r_itrf = W Rz(GMST82(UT1)) r_teme, v with -omega x r.
// statesAt() (many instants, the exact predictor's grids) propagates with
// Sgp4::propagateMany (vectorised over times) and evaluates the Earth
// rotation once per instant from a linear model of GMST82 per UTC day:
// GMST82 is a cubic in UT1 whose second derivative (0.186 s per century^2)
// makes a linear model over one day exact to 2e-15 rad, i.e. 1e-8 m at LEO;
// one anchor per UTC day (exact eraGmst82 at 0 h UTC and its rate) also
// keeps each leap second where ERFA puts it. Minutes since epoch follow the
// same anchors (Vallado's UTC Julian-date difference, leap seconds not
// counted). stateAt() evaluates ERFA at the instant itself; both agree to
// < 10 um (tested; the rounding of the two time paths, ~1e-9 s).
//
// Radius bounds (for the exact predictor's screening) from the mean
// elements and the osculating orbits at both ends of the span:
//   r_min = min(a) (1 - e_max) - 50 km,  r_max = max(a) (1 + e_max) + 50 km
// with a over the mean semi-major axis (un-Kozai'd mean motion) and the
// osculating (vis-viva) semi-major axes at begin and end (so drag decay over
// the span is inside), e_max = max(mean e, osculating e at both ends) + 0.01.
// SGP4's short-period and long-period radius terms at LEO are a few km, its
// drag decay is monotonic, so this envelope is sound with tens of km to spare.
//
// SGP4 errors (decayed, eccentricity out of range) at an instant throw
// Error(kNumerical) naming the satellite, the instant and Vallado's code.
// The constructor also refuses (kNumerical) an element set whose SGP4 output
// at the start, middle or end of the span has an osculating semi-major axis
// more than 50 % away from the mean one: SGP4 raises no code for some stale
// high-drag sets and returns states at millions of km (one satellite of the
// 2020-12-01 catalog, 35468, 26 days after its epoch).

#include <string>
#include <vector>

#include "core/flyby/ephemeris.h"
#include "core/sgp4/sgp4.h"
#include "core/time/earth_orientation.h"

namespace ogns {

class Sgp4Ephemeris final : public ItrfEphemeris {
 public:
  // Throws Error(kUnprocessable) when the element set cannot be initialised
  // (its SGP4 init error), Error(kInvalidArgument) for stop <= start.
  Sgp4Ephemeris(const sgp4::MeanElements& elements, const Instant& start, const Instant& stop,
                const EarthOrientation& eop = {}, sgp4::GravityModel gravity = sgp4::GravityModel::kWgs72);

  StateItrf stateAt(const Instant& t) const override;
  void statesAt(const Instant* t, std::size_t n, StateItrf* out) const override;
  Instant begin() const override { return start_; }
  Instant end() const override { return stop_; }
  double minRadius() const override { return r_min_; }
  double maxRadius() const override { return r_max_; }

  // TEME state at t (no frame conversion).
  StateTeme temeAt(const Instant& t) const;
  const sgp4::Sgp4& propagator() const { return sgp4_; }
  const sgp4::MeanElements& elements() const { return elements_; }
  const EarthOrientation& earthOrientation() const { return eop_; }
  // Mean-motion period [s].
  double periodSeconds() const { return sgp4_.periodMinutes() * 60.0; }
  // "sgp4:27391 epoch 2007-03-21T03:00:00.000Z".
  std::string describe() const;

 private:
  struct DayAnchor {
    Instant t;              // 0 h UTC of the day (or the span start)
    double tsince_min = 0;  // SGP4 minutes since epoch at t
    double gmst_rad = 0;    // GMST82 at t
    double gmst_rate = 0;   // dGMST/dt [rad/s]
  };
  const DayAnchor& anchorFor(const Instant& t) const;

  sgp4::MeanElements elements_;
  sgp4::Sgp4 sgp4_;
  Instant start_, stop_;
  EarthOrientation eop_;
  Eigen::Matrix3d polar_;  // W (identity without EOP table values)
  double omega_radps_ = 0.0;
  std::vector<DayAnchor> anchors_;  // sorted, the first at or before start_
  double r_min_ = 0.0, r_max_ = 0.0;
};

}  // namespace ogns
