#include "core/sim/gps_reference_constellation.h"

#include <charconv>
#include <cmath>
#include <numbers>

#include "core/error.h"
#include "core/gnss/gps_constants.h"
#include "core/orbit/orbit_constants.h"
#include "core/sim/sim_random.h"

namespace ogns::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

double wrapPi(double x) {
  x = std::fmod(x, 2.0 * std::numbers::pi);
  if (x > std::numbers::pi) x -= 2.0 * std::numbers::pi;
  if (x <= -std::numbers::pi) x += 2.0 * std::numbers::pi;
  return x;
}

// Argument of latitude and node longitude of a slot at GPS time t [rad].
void slotAngles(int slot, const Instant& t, double& u, double& lambda) {
  const ReferenceOrbit& o = referenceOrbit();
  const GpsSlot& s = referenceSlots()[static_cast<std::size_t>(slot)];
  const Duration dt = t - o.epoch;
  // Reduce the long spans (decades) exactly-ish: whole seconds and fraction
  // separately, angles wrapped after each product.
  const double whole = static_cast<double>(dt.wholeSeconds()), frac = dt.fraction();
  auto angle = [&](double rate) { return wrapPi(std::fmod(rate * whole, 2.0 * std::numbers::pi) + rate * frac); };
  u = wrapPi(s.arg_lat_deg * kDeg + angle(o.mean_motion_radps));
  const double raan = s.raan_deg * kDeg + angle(o.node_rate_radps);
  const double gha = o.gha_rad + angle(gps::kOmegaEarth);
  lambda = wrapPi(raan - gha);
}

}  // namespace

const std::array<GpsSlot, 24>& referenceSlots() {
  // GPS SPS Performance Standard 2008, Table 3.1-1 (2001 edition Table 3-1).
  static const std::array<GpsSlot, 24> slots = {{
      {"A1", 272.847, 268.126}, {"A2", 272.847, 161.786}, {"A3", 272.847, 11.676},  {"A4", 272.847, 41.806},
      {"B1", 332.847, 80.956},  {"B2", 332.847, 173.336}, {"B3", 332.847, 309.976}, {"B4", 332.847, 204.376},
      {"C1", 32.847, 111.876},  {"C2", 32.847, 11.796},   {"C3", 32.847, 339.666},  {"C4", 32.847, 241.556},
      {"D1", 92.847, 135.226},  {"D2", 92.847, 265.446},  {"D3", 92.847, 35.156},   {"D4", 92.847, 167.356},
      {"E1", 152.847, 197.046}, {"E2", 152.847, 302.596}, {"E3", 152.847, 66.066},  {"E4", 152.847, 333.686},
      {"F1", 212.847, 238.886}, {"F2", 212.847, 345.226}, {"F3", 212.847, 105.206}, {"F4", 212.847, 135.346},
  }};
  return slots;
}

const ReferenceOrbit& referenceOrbit() {
  static const ReferenceOrbit o = [] {
    ReferenceOrbit r;
    r.inclination_rad = 55.0 * kDeg;
    r.mean_motion_radps = std::sqrt(gps::kMu / (r.a_m * r.a_m * r.a_m));
    const double ra = orbit::kREgm96 / r.a_m;
    r.node_rate_radps = -1.5 * r.mean_motion_radps * orbit::kJ2Egm96 * ra * ra * std::cos(r.inclination_rad);
    r.epoch = Instant::fromUtc(1993, 7, 1);
    r.gha_rad = (18.0 + 36.0 / 60.0 + 14.4 / 3600.0) * 15.0 * kDeg;
    return r;
  }();
  return o;
}

Eigen::Vector3d referenceSlotPosition(int slot_index, const Instant& t) {
  double u = 0.0, lambda = 0.0;
  slotAngles(slot_index, t, u, lambda);
  const ReferenceOrbit& o = referenceOrbit();
  const double xp = o.a_m * std::cos(u), yp = o.a_m * std::sin(u);
  const double ci = std::cos(o.inclination_rad), si = std::sin(o.inclination_rad);
  const double cl = std::cos(lambda), sl = std::sin(lambda);
  return {xp * cl - yp * ci * sl, xp * sl + yp * ci * cl, yp * si};
}

double roundToSignificantDigits(double v, int digits) {
  if (!std::isfinite(v) || v == 0.0) return v;
  char buf[64];
  const auto w = std::to_chars(buf, buf + sizeof buf, v, std::chars_format::scientific, digits - 1);
  double out = v;
  std::from_chars(buf, w.ptr, out, std::chars_format::scientific);
  return out;
}

std::vector<GpsEphemeris> referenceConstellationRecords(const Instant& start, const Instant& stop, std::uint64_t seed,
                                                        const ReferenceConstellationOptions& opt) {
  if (stop < start) {
    throw Error(ErrorCode::kInvalidArgument, "reference constellation: stop is before start",
                {.field = "stop", .expected = ">= " + start.toIso8601(0), .got = stop.toIso8601(0)});
  }
  if (!(opt.toe_interval_s > 0.0) || opt.toe_interval_s > opt.fit_interval_h * 3600.0 ||
      std::fmod(opt.toe_interval_s, 1.0) != 0.0) {
    throw Error(ErrorCode::kInvalidArgument, "reference constellation: toe interval must be a whole number of seconds in (0, fit interval]",
                {.field = "toe_interval_s", .expected = "e.g. 3600 or 7200", .got = std::to_string(opt.toe_interval_s)});
  }
  const auto step = static_cast<std::int64_t>(opt.toe_interval_s);
  const std::int64_t s0 = start.sinceGpsEpoch().wholeSeconds();
  const std::int64_t s1 = stop.sinceGpsEpoch().wholeSeconds() + (stop.sinceGpsEpoch().fraction() > 0.0 ? 1 : 0);
  auto floorDiv = [](std::int64_t a, std::int64_t b) { return a / b - ((a % b != 0) && ((a < 0) != (b < 0))); };
  const std::int64_t k0 = floorDiv(s0, step);
  const std::int64_t k1 = -floorDiv(-s1, step);  // ceil
  const ReferenceOrbit& o = referenceOrbit();
  auto q = [](double v) { return roundToSignificantDigits(v, 13); };

  std::vector<GpsEphemeris> out;
  out.reserve(static_cast<std::size_t>(24 * (k1 - k0 + 1)));
  for (int slot = 0; slot < 24; ++slot) {
    const int prn = slot + 1;
    SimRandom rng(seed, SimStream::kGpsClock, static_cast<std::uint64_t>(prn));
    const double af0_ref = rng.uniform(-opt.af0_max_s, opt.af0_max_s);
    const double af1 = q(rng.uniform(-opt.af1_max_sps, opt.af1_max_sps));
    const double tgd = q(rng.uniform(-opt.tgd_max_s, opt.tgd_max_s));
    const Instant clock_ref = Instant::fromGpsSeconds(static_cast<double>(k0 * step));
    for (std::int64_t k = k0; k <= k1; ++k) {
      GpsEphemeris e;
      e.sat = SatelliteId{GnssSystem::kGps, prn};
      const Instant toe = Instant::fromGpsSinceEpoch(Duration::fromParts(k * step, 0.0));
      const GpsWeekTow wt = toe.gpsWeekTow();
      e.toc = toe;
      e.af0_s = q(af0_ref + af1 * (toe - clock_ref).toSeconds());
      e.af1_sps = af1;
      e.af2_sps2 = 0.0;
      e.iodc = static_cast<int>(((k % 1024) + 1024) % 1024);
      e.iode = e.iodc & 0xFF;
      e.tgd_s = tgd;
      e.ura_m = opt.ura_m;
      e.health = 0;
      e.week = wt.week;
      e.l2_codes = 1;
      e.l2p_flag = 0;
      e.toe = toe;
      e.toe_sow = wt.tow;
      e.sqrt_a = q(std::sqrt(o.a_m));
      e.e = 0.0;
      double u = 0.0, lambda = 0.0;
      slotAngles(slot, toe, u, lambda);
      e.m0_rad = q(u);
      e.omega_rad = 0.0;
      e.i0_rad = q(o.inclination_rad);
      e.omega0_rad = q(wrapPi(lambda + gps::kOmegaEarth * wt.tow));
      e.omega_dot_radps = q(o.node_rate_radps);
      e.has_transmission_time = true;
      e.transmission_time = toe - Duration::seconds(opt.fit_interval_h * 1800.0);
      e.fit_interval_h = opt.fit_interval_h;
      out.push_back(e);
    }
  }
  return out;
}

}  // namespace ogns::sim
