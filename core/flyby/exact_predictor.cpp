#include "core/flyby/exact_predictor.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>

#include "core/error.h"
#include "core/flyby/sun_elevation.h"
#include "core/frames/topocentric.h"
#include "core/gnss/gps_constants.h"
#include "core/math/scalar_solvers.h"

namespace ogns {

namespace {

constexpr double kMuEarth = 3.986004418e14;                         // [m^3/s^2] (IERS 2010 / EGM2008)
constexpr double kVerticalMargin = 0.2 * std::numbers::pi / 180.0;  // geodetic vs geocentric vertical
constexpr double kOmegaEarth = 7.2921151467e-5;                     // [rad/s]

// Samples of the ITRF state at increasing times (seconds from `t0`).
struct Samples {
  std::vector<double> t;  // [s] since t0
  std::vector<StateItrf> s;
};

// Cubic Hermite interpolation of position on [t_k, t_k+1] from positions and
// velocities at both ends.
Eigen::Vector3d hermite(const Samples& smp, std::size_t k, double tau) {
  const double h = smp.t[k + 1] - smp.t[k];
  const double x = (tau - smp.t[k]) / h;
  const double x2 = x * x, x3 = x2 * x;
  const double h00 = 2 * x3 - 3 * x2 + 1, h10 = x3 - 2 * x2 + x, h01 = -2 * x3 + 3 * x2, h11 = x3 - x2;
  return h00 * smp.s[k].r_m + h10 * h * smp.s[k].v_mps + h01 * smp.s[k + 1].r_m + h11 * h * smp.s[k + 1].v_mps;
}

struct TargetGeometry {
  Eigen::Vector3d site;          // ITRF position of the site [m]
  Eigen::Vector3d up;            // ellipsoid normal (the topocentric up axis)
  Eigen::Vector3d u_geocentric;  // unit vector of the site position
  double psi = -1.0;             // half angle of the visibility cone [rad]; < 0 = never visible
  double cos_screen = -2.0;      // cos of the widened visibility cone; -2 = never visible
  double sin_mask = 0.0;
  // The search function g = sin(elevation) - sin(mask): same roots and the
  // same maximum as elevation - mask, without an asin per evaluation.
  double g(const Eigen::Vector3d& r) const {
    const Eigen::Vector3d d = r - site;
    return up.dot(d) / d.norm() - sin_mask;
  }
};

// Screening widening chosen by a cost model when the caller gives none:
// ephemeris evaluations on the coarse grid (span / h_c, h_c = 2 w / omega_max)
// plus fine samples of the flagged windows, whose share of the span is
// estimated for each target as the fraction of the sphere inside the
// widened cone psi + 2 w (cone + widening + the h_c / 2 extension of each
// window), 1 - prod(1 - f_k) for the union, and the per-target refinement
// at 0.1 evaluation per target sample. The widening never affects which
// passes are found (stage 1 is sound for any w), only the work.
double chooseWidening(const std::vector<TargetGeometry>& geo, double omega_max, double h_f) {
  constexpr double kDeg = std::numbers::pi / 180.0;
  double best_w = 2.0 * kDeg, best_cost = 1e300;
  for (double wd : {1.0, 1.5, 2.0, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0, 12.0}) {
    const double w = wd * kDeg;
    const double h_c = std::clamp(2.0 * w / omega_max, 1.0, 600.0);
    double miss = 1.0, sum = 0.0;
    for (const TargetGeometry& g : geo) {
      if (g.psi < 0.0) continue;
      const double f = 0.5 * (1.0 - std::cos(std::min(g.psi + 2.0 * w, std::numbers::pi)));
      miss *= 1.0 - f;
      sum += f;
    }
    const double cost = 1.0 / h_c + ((1.0 - miss) + 0.1 * sum) / std::min(h_f, h_c);  // per second of span
    if (cost < best_cost) {
      best_cost = cost;
      best_w = w;
    }
  }
  return best_w;
}

}  // namespace

std::vector<Pass> findPassesExact(const ItrfEphemeris& eph, std::span<const Target> targets, const Instant& start,
                                  const Instant& stop, const ExactSearchOptions& opt, ExactSearchStats* stats) {
  if (!(start < stop)) {
    throw Error(ErrorCode::kInvalidArgument, "flyby search window is empty or reversed",
                {.field = "window", .expected = "start < stop", .got = start.toIso8601() + " .. " + stop.toIso8601()});
  }
  if (start < eph.begin() || eph.end() < stop) {
    throw Error(ErrorCode::kOutOfRange, "flyby search window exceeds the ephemeris span",
                {.field = "window",
                 .expected = eph.begin().toIso8601() + " .. " + eph.end().toIso8601(),
                 .got = start.toIso8601() + " .. " + stop.toIso8601()});
  }
  const double r_min = eph.minRadius(), r_max = eph.maxRadius();
  if (!(r_min > 0.0) || r_max < r_min) {
    throw Error(ErrorCode::kInvalidArgument, "ephemeris radius bounds are invalid", {.field = "radius"});
  }
  const double omega_max = std::sqrt(2.0 * kMuEarth / r_min) / r_min + kOmegaEarth;  // [rad/s]
  const double span = (stop - start).toSeconds();
  const double d4 = 10.0 * kMuEarth * kMuEarth / std::pow(r_min, 5);  // bound on |r''''| [m/s^4]
  double h_f = opt.fine_step_s > 0.0 ? opt.fine_step_s : std::pow(384.0 * opt.interpolation_tolerance_m / d4, 0.25);
  h_f = std::clamp(h_f, 0.5, 300.0);

  // --- target geometry ------------------------------------------------------
  std::vector<TargetGeometry> geo;
  geo.reserve(targets.size());
  double r_site_max = 0.0;
  for (const Target& tg : targets) {
    const Topocentric topo(tg.site);
    TargetGeometry g;
    g.site = topo.siteItrf();
    g.up = topo.itrfToEnu().row(2).transpose();
    g.u_geocentric = g.site.normalized();
    g.sin_mask = std::sin(tg.min_elevation_rad);
    const double R = g.site.norm();
    r_site_max = std::max(r_site_max, R);
    const double c = R * std::cos(tg.min_elevation_rad) / r_max;
    if (c < 1.0) g.psi = std::acos(c) - tg.min_elevation_rad + kVerticalMargin;
    geo.push_back(std::move(g));
  }
  const double margin = opt.screening_margin_rad > 0.0 ? opt.screening_margin_rad : chooseWidening(geo, omega_max, h_f);
  double h_c = opt.coarse_step_s > 0.0 ? opt.coarse_step_s : 2.0 * margin / omega_max;
  h_c = std::clamp(h_c, 1.0, 600.0);
  h_f = std::min(h_f, h_c);
  const double widen = omega_max * h_c / 2.0;
  for (TargetGeometry& g : geo) {
    if (g.psi >= 0.0) g.cos_screen = std::cos(std::min(g.psi + widen, std::numbers::pi));
  }
  // Bound on |dg/dt| (g = sin elevation - sin mask): |d elevation/dt| <= |v| / range,
  // |v| <= escape speed at r_min + Earth rotation at r_max, range >= r_min - R_site.
  const double g_rate_max =
      (std::sqrt(2.0 * kMuEarth / r_min) + kOmegaEarth * r_max) / std::max(r_min - r_site_max, 1.0e4);

  // Seconds since start -> instant, clamped to [start, stop]: the span
  // round-trips through a double, so start + seconds(span) can land a few
  // attoseconds after a stop with fractional seconds, which an ephemeris
  // with a hard end (Sgp4Ephemeris) refuses.
  auto at = [&](double tau) {
    if (tau >= span) return stop;
    if (tau <= 0.0) return start;
    const Instant t = start + Duration::seconds(tau);
    return stop < t ? stop : t;
  };

  // --- 1. coarse screening ----------------------------------------------------
  const auto n_coarse = static_cast<std::size_t>(std::ceil(span / h_c)) + 1;
  std::vector<Instant> tc(n_coarse);
  for (std::size_t i = 0; i < n_coarse; ++i)
    tc[i] = at(static_cast<double>(i) * h_c);
  std::vector<StateItrf> sc(n_coarse);
  eph.statesAt(tc.data(), n_coarse, sc.data());
  std::vector<Eigen::Vector3d> uc(n_coarse);
  // Rounding slack on the envelope (1e-9 relative, ~7 mm at LEO): an
  // ephemeris that declares its exact radius (a circular orbit) must not be
  // refused for the last bit of |r|; the screening margins are metres.
  const double r_slack = 1e-9 * r_max;
  for (std::size_t i = 0; i < n_coarse; ++i) {
    const double r = sc[i].r_m.norm();
    if (!(r >= r_min - r_slack && r <= r_max + r_slack)) {
      // The screening is sound only inside the declared envelope.
      throw Error(ErrorCode::kNumerical,
                  "the ephemeris leaves its own radius bounds: the flyby search would not be sound",
                  {.field = "radius",
                   .expected = std::to_string(r_min / 1e3) + " .. " + std::to_string(r_max / 1e3) + " km",
                   .got = std::to_string(r / 1e3) + " km at " + tc[i].toIso8601()});
    }
    uc[i] = sc[i].r_m / r;
  }
  // Per target: flagged intervals [a, b] in seconds from start.
  std::vector<std::vector<std::pair<double, double>>> windows(targets.size());
  for (std::size_t k = 0; k < geo.size(); ++k) {
    if (geo[k].cos_screen < -1.5) continue;
    auto& w = windows[k];
    for (std::size_t i = 0; i < n_coarse; ++i) {
      const double ti = std::min(span, static_cast<double>(i) * h_c);
      if (uc[i].dot(geo[k].u_geocentric) < geo[k].cos_screen) continue;
      const double a = std::max(0.0, ti - h_c / 2), b = std::min(span, ti + h_c / 2);
      if (!w.empty() && a <= w.back().second + 1e-9) {
        w.back().second = b;
      } else {
        w.emplace_back(a, b);
      }
    }
  }
  // Union over targets for shared fine sampling.
  std::vector<std::pair<double, double>> all;
  for (const auto& w : windows) all.insert(all.end(), w.begin(), w.end());
  std::sort(all.begin(), all.end());
  std::vector<std::pair<double, double>> merged;
  for (const auto& iv : all) {
    if (!merged.empty() && iv.first <= merged.back().second + h_f) {
      merged.back().second = std::max(merged.back().second, iv.second);
    } else {
      merged.push_back(iv);
    }
  }

  // --- 2. fine sampling of the union ------------------------------------------
  std::vector<Samples> fine(merged.size());
  std::size_t n_fine_total = 0;
  for (std::size_t m = 0; m < merged.size(); ++m) {
    const auto [a, b] = merged[m];
    const auto n = static_cast<std::size_t>(std::ceil((b - a) / h_f)) + 1;
    Samples& smp = fine[m];
    smp.t.resize(n);
    for (std::size_t i = 0; i < n; ++i) smp.t[i] = std::min(b, a + static_cast<double>(i) * h_f);
    if (n >= 2 && smp.t[n - 1] - smp.t[n - 2] < 1e-6) {  // avoid a degenerate last interval
      smp.t.pop_back();
      smp.t.back() = b;
    }
    std::vector<Instant> ti(smp.t.size());
    for (std::size_t i = 0; i < smp.t.size(); ++i) ti[i] = at(smp.t[i]);
    smp.s.resize(smp.t.size());
    eph.statesAt(ti.data(), ti.size(), smp.s.data());
    n_fine_total += smp.t.size();
  }
  if (stats) {
    stats->coarse_evaluations = n_coarse;
    stats->fine_evaluations = n_fine_total;
    stats->coarse_step_s = h_c;
    stats->fine_step_s = h_f;
  }

  // --- 3. per target refinement -----------------------------------------------
  std::vector<Pass> passes;
  std::vector<double> gs;
  std::unique_ptr<SunElevation> sun;
  const double tol = opt.time_tolerance_s;
  for (std::size_t k = 0; k < geo.size(); ++k) {
    const TargetGeometry& g = geo[k];
    for (const auto& [wa, wb] : windows[k]) {
      // The fine block that holds this window.
      const auto it = std::upper_bound(merged.begin(), merged.end(), wa,
                                       [](double v, const std::pair<double, double>& iv) { return v < iv.first; });
      const std::size_t m = static_cast<std::size_t>(it - merged.begin()) - 1;
      const Samples& smp = fine[m];
      auto segment = [&](double tau) {
        auto j = static_cast<std::size_t>(std::upper_bound(smp.t.begin(), smp.t.end(), tau) - smp.t.begin());
        j = std::clamp<std::size_t>(j, 1, smp.t.size() - 1);
        return j - 1;
      };
      auto gfun = [&](double tau) {
        const std::size_t j = segment(tau);
        return g.g(hermite(smp, j, tau));
      };
      // Sample indices covering [wa, wb].
      std::size_t i0 = segment(wa), i1 = segment(wb) + 1;
      gs.clear();
      for (std::size_t i = i0; i <= i1; ++i) gs.push_back(g.g(smp.s[i].r_m));
      const std::size_t n = gs.size();
      // g at a sample of the block (from gs inside the window).
      auto gval = [&](std::size_t i) { return i >= i0 && i <= i1 ? gs[i - i0] : g.g(smp.s[i].r_m); };
      // A maximum between samples exceeds the sampled value by at most
      // g_rate_max * h_f: local maxima lower than that cannot reach the mask.
      const double prune = -g_rate_max * h_f;
      // Local maxima of the sampled g, refined; then group into passes.
      struct Peak {
        double t, g;
      };
      std::vector<Peak> peaks;
      for (std::size_t i = 0; i < n; ++i) {
        const bool left_ok = i == 0 || gs[i] >= gs[i - 1];
        const bool right_ok = i + 1 == n || gs[i] > gs[i + 1];
        if (!(left_ok && right_ok) || gs[i] < prune) continue;
        const double a = smp.t[i0 + (i == 0 ? 0 : i - 1)];
        const double b = smp.t[i0 + std::min(i + 1, n - 1)];
        math::Maximum mx = (b > a) ? math::maximize(gfun, a, b, tol) : math::Maximum{a, gs[i]};
        if (gs[i] > mx.fx) mx = {smp.t[i0 + i], gs[i]};
        peaks.push_back({mx.x, mx.fx});
      }
      // Walk the peaks: each peak above zero belongs to a pass; find its
      // rise before and set after by root finding between samples.
      double covered_until = -1.0;
      for (const Peak& pk : peaks) {
        if (pk.g <= 0.0 || pk.t <= covered_until) continue;
        // Rise: last sample before the peak with g <= 0.
        double rise = -1.0;
        bool starts_at_window = false;
        {
          std::size_t i = i0;
          for (std::size_t q = i0; q <= i1 && smp.t[q] <= pk.t; ++q) i = q;
          double tb = pk.t, gb = pk.g;
          for (;; --i) {
            const double ta = smp.t[i];
            const double ga = ta == tb ? gb : gval(i);
            if (ga <= 0.0) {
              rise = math::findRoot(gfun, ta, tb, ga, gb, tol);
              break;
            }
            if (i == 0 || smp.t[i] <= 0.0) {
              if (smp.t[i] <= 0.0) {  // above the mask at the search start
                rise = 0.0;
                starts_at_window = true;
              }
              break;
            }
            tb = ta;
            gb = ga;
          }
          if (rise < 0.0) continue;  // cannot happen for windows built in stage 1; be safe
        }
        // Set: first sample after the peak with g <= 0.
        double set = -1.0;
        bool ends_at_window = false;
        {
          std::size_t i = i0;
          while (i + 1 < smp.t.size() && smp.t[i] <= pk.t) ++i;
          double ta = pk.t, ga = pk.g;
          for (;; ++i) {
            const double tb2 = smp.t[i];
            const double gb2 = tb2 == ta ? ga : gval(i);
            if (gb2 <= 0.0) {
              set = math::findRoot(gfun, ta, tb2, ga, gb2, tol);
              break;
            }
            if (i + 1 >= smp.t.size()) {
              if (tb2 >= span - 1e-9) {
                set = span;
                ends_at_window = true;
              }
              break;
            }
            ta = tb2;
            ga = gb2;
          }
          if (set < 0.0) continue;
        }
        // Culmination: the highest peak inside [rise, set].
        Peak best = pk;
        for (const Peak& other : peaks)
          if (other.t >= rise && other.t <= set && other.g > best.g) best = other;
        covered_until = set;
        Pass p;
        p.target = k;
        p.rise = at(rise);
        p.set = at(set);
        p.culmination = at(best.t);
        p.max_elevation_rad = std::asin(std::clamp(best.g + g.sin_mask, -1.0, 1.0));
        p.starts_at_window = starts_at_window;
        p.ends_at_window = ends_at_window;
        // Daylight condition.
        if (targets[k].min_sun_elevation_rad) {
          if (!sun) sun = std::make_unique<SunElevation>(start + Duration::seconds(span / 2), opt.eop);
          const double min_sun = *targets[k].min_sun_elevation_rad;
          auto sfun = [&](double tau) {
            return sun->elevation(targets[k].site, at(tau)) - min_sun;
          };
          const double s_rise = sfun(rise), s_set = sfun(set);
          if (s_rise < 0.0 && s_set < 0.0) continue;  // in darkness (passes last minutes; the Sun moves 0.25 deg/min)
          if (s_rise < 0.0) {
            rise = math::findRoot(sfun, rise, set, s_rise, s_set, tol);
            p.rise = at(rise);
            p.sun_clipped = true;
            p.starts_at_window = false;
          } else if (s_set < 0.0) {
            set = math::findRoot(sfun, rise, set, s_rise, s_set, tol);
            p.set = at(set);
            p.sun_clipped = true;
            p.ends_at_window = false;
          }
          if (p.sun_clipped && (p.culmination < p.rise || p.set < p.culmination)) {
            // Highest point of the daylight part is at its edge nearer the true culmination.
            p.culmination = p.culmination < p.rise ? p.rise : p.set;
            const double tc2 = (p.culmination - start).toSeconds();
            p.max_elevation_rad = std::asin(std::clamp(gfun(tc2) + g.sin_mask, -1.0, 1.0));
          }
        }
        passes.push_back(p);
      }
    }
  }
  std::sort(passes.begin(), passes.end(),
            [](const Pass& a, const Pass& b) { return a.rise < b.rise || (a.rise == b.rise && a.target < b.target); });
  return passes;
}

}  // namespace ogns
