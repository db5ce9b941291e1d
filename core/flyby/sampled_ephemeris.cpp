#include "core/flyby/sampled_ephemeris.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/gnss/gnss_time_system.h"

namespace ogns {

namespace {
constexpr double kMaxRadialAccel = 10.0;  // bound on |d2r/dt2| [m/s^2] (see the header)
constexpr double kRadiusMargin = 1000.0;  // [m]
}  // namespace

SampledEphemeris::SampledEphemeris(std::vector<TimedStateItrf> samples, std::string name,
                                   OrbitInterpolationOptions options, double nominal_interval_s)
    : samples_(std::move(samples)), name_(std::move(name)), options_(options), nominal_interval_s_(nominal_interval_s) {
  const auto need = static_cast<std::size_t>(std::max(options_.order, 1)) + 1;
  if (samples_.size() < need) {
    throw Error(ErrorCode::kInvalidArgument, name_ + ": too few samples for the interpolation order",
                {.field = "samples", .expected = ">= " + std::to_string(need), .got = std::to_string(samples_.size())});
  }
  double h_max = 0.0;
  r_min_ = r_max_ = samples_.front().s.r_m.norm();
  for (std::size_t i = 0; i < samples_.size(); ++i) {
    const double r = samples_[i].s.r_m.norm();
    if (!std::isfinite(r) || r <= 0.0) {
      throw Error(ErrorCode::kInvalidArgument, name_ + ": sample position is not finite or zero",
                  {.field = "samples", .got = formatGpsTime(samples_[i].t)});
    }
    r_min_ = std::min(r_min_, r);
    r_max_ = std::max(r_max_, r);
    if (i > 0) {
      const double h = (samples_[i].t - samples_[i - 1].t).toSeconds();
      if (!(h > 0.0)) {
        throw Error(ErrorCode::kInvalidArgument, name_ + ": samples are not strictly increasing in time",
                    {.field = "samples", .expected = "increasing times", .got = formatGpsTime(samples_[i].t)});
      }
      h_max = std::max(h_max, h);
    }
  }
  const double bulge = 0.5 * kMaxRadialAccel * (h_max / 2.0) * (h_max / 2.0) + kRadiusMargin;
  r_min_ = std::max(r_min_ - bulge, 1.0);
  r_max_ += bulge;
}

EphemerisStatus SampledEphemeris::interpolate(const Instant& t, StateItrf& out) const {
  return interpolateOrbit(samples_, nominal_interval_s_, t, options_, out);
}

StateItrf SampledEphemeris::stateAt(const Instant& t) const {
  StateItrf s;
  const EphemerisStatus st = interpolate(t, s);
  if (st != EphemerisStatus::kOk) {
    throw Error(ErrorCode::kOutOfRange,
                name_ + ": no state at " + formatGpsTime(t, 3) + ": " + ephemerisStatusMessage(st),
                {.field = "t",
                 .expected = formatGpsTime(begin()) + " .. " + formatGpsTime(end()) + " without gaps",
                 .got = formatGpsTime(t, 3)});
  }
  return s;
}

}  // namespace ogns
