#include "core/imaging/imaging_planner.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "core/error.h"
#include "core/frames/geodetic.h"
#include "core/math/scalar_solvers.h"

namespace ogns::imaging {

namespace {

constexpr double kRad2Deg = 180.0 / 3.14159265358979323846;
constexpr double kTimeTolS = 1e-3;

std::string fmt(const char* f, double a, double b = 0.0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}

AttitudeSegment seg(SegmentKind k, const Instant& a, const Instant& b) {
  AttitudeSegment s;
  s.kind = k;
  s.start = a;
  s.end = b;
  return s;
}

// A slew that ends at `target_attitude` at t_end = t_img - settle.
struct PlannedSlew {
  Instant start;
  EigenaxisSlew slew;
  bool ok = true;  // the slew ends by the image start minus settle
  bool fitsAfter(const Instant& t) const { return ok && start >= t; }
};

}  // namespace

const char* imagingStatusName(ImagingStatus s) {
  switch (s) {
    case ImagingStatus::kImageable: return "imageable";
    case ImagingStatus::kOffNadirTooLarge: return "off_nadir_too_large";
    case ImagingStatus::kWindowTooShort: return "window_too_short";
    case ImagingStatus::kSlewTooLong: return "slew_too_long";
    case ImagingStatus::kOverlapsTarget: return "overlaps_target";
  }
  return "?";
}

const char* segmentKindName(SegmentKind k) {
  switch (k) {
    case SegmentKind::kRest: return "rest";
    case SegmentKind::kHold: return "hold";
    case SegmentKind::kSlew: return "slew";
    case SegmentKind::kTrack: return "track";
  }
  return "?";
}

void validateImagingConfig(const ImagingConfig& c) {
  validatePointing(c.pointing);
  validateAgility(c.agility);
  auto nonneg = [](double v, const char* field) {
    if (!std::isfinite(v) || v < 0.0) {
      throw Error(ErrorCode::kInvalidArgument, std::string(field) + " must be >= 0", {.field = field, .got = std::to_string(v)});
    }
  };
  if (!(c.max_off_nadir_rad > 0.0) || !(c.max_off_nadir_rad < 1.5707963267948966)) {
    throw Error(ErrorCode::kInvalidArgument, "max_off_nadir must be in (0, 90) deg",
                {.field = "max_off_nadir_deg", .got = std::to_string(c.max_off_nadir_rad * kRad2Deg)});
  }
  nonneg(c.min_image_s, "min_image_s");
  nonneg(c.image_duration_s, "image_duration_s");
  nonneg(c.settle_s, "settle_s");
  if (!(c.search_step_s > 0.0)) throw Error(ErrorCode::kInvalidArgument, "search_step_s must be > 0", {.field = "search_step_s"});
}

ImagingPlan planImaging(const PointingGeometry& geo, std::span<const Pass> passes, std::span<const Target> targets,
                        const Instant& start, const Instant& stop, const ImagingConfig& config) {
  validateImagingConfig(config);
  if (!(start < stop)) throw Error(ErrorCode::kInvalidArgument, "empty imaging horizon", {.field = "horizon"});
  ImagingPlan plan;
  plan.start = start;
  plan.stop = stop;
  plan.config = config;
  const double limit = config.max_off_nadir_rad;
  const AgilityConfig& ag = config.agility;

  std::vector<Eigen::Vector3d> sites;
  sites.reserve(targets.size());
  for (const Target& t : targets) sites.push_back(geodeticToItrf(t.site));

  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < passes.size(); ++i) {
    if (passes[i].target >= targets.size()) {
      throw Error(ErrorCode::kInvalidArgument, "a pass names a target outside the target list", {.field = "passes"});
    }
    if (passes[i].set > start && passes[i].rise < stop) order.push_back(i);
  }
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return passes[a].rise < passes[b].rise; });

  // Planner state: what the satellite does after the last image.
  Instant free_at = start;           // end of the last image (or the horizon start)
  bool at_rest = true;
  attitude::Quaternion q_free = attitude::Quaternion::Identity();  // held after the last image
  std::optional<std::size_t> last_imaged;
  Instant cursor = start;            // end of the timeline so far
  auto push = [&](AttitudeSegment s) {
    if (s.end < s.start) s.end = s.start;
    if (s.end - s.start > Duration::seconds(0.0) || s.kind == SegmentKind::kSlew) plan.timeline.push_back(s);
    cursor = s.end;
  };

  // Slew from rest that ends (plus settle) at t_img: the rest attitude at the
  // slew's own start, by fixed-point iteration on the slew time.
  auto slewFromRest = [&](const Instant& t_img, const attitude::Quaternion& q_img) {
    const Instant t_end = t_img - Duration::seconds(config.settle_s);
    double T = slewDuration(geo.restAttitude(t_end), q_img, ag);
    Instant s0 = t_end - Duration::seconds(T);
    EigenaxisSlew s(geo.restAttitude(s0), q_img, ag);
    for (int k = 0; k < 8; ++k) {
      const double late = (s0 + Duration::seconds(s.duration()) - t_end).toSeconds();
      if (late <= 0.0 && late > -1e-3) break;
      s0 = s0 - Duration::seconds(late > 0.0 ? late + 1e-4 : late);  // late < -1 ms: start later
      s = EigenaxisSlew(geo.restAttitude(s0), q_img, ag);
    }
    const bool ok = !(s0 + Duration::seconds(s.duration()) > t_end + Duration::seconds(1e-6));
    return PlannedSlew{s0, s, ok};
  };
  auto slewFrom = [&](const attitude::Quaternion& q0, const Instant& t_img, const attitude::Quaternion& q_img) {
    EigenaxisSlew s(q0, q_img, ag);
    return PlannedSlew{t_img - Duration::seconds(config.settle_s + s.duration()), s, true};
  };
  // Back to rest from the held attitude at t0: ends at the rest attitude of its end.
  auto slewToRest = [&](const attitude::Quaternion& q0, const Instant& t0) {
    double T = slewDuration(q0, geo.restAttitude(t0), ag);
    for (int k = 0; k < 3; ++k) T = slewDuration(q0, geo.restAttitude(t0 + Duration::seconds(T)), ag);
    return EigenaxisSlew(q0, geo.restAttitude(t0 + Duration::seconds(T)), ag);
  };

  for (std::size_t pi : order) {
    const Pass& p = passes[pi];
    FlybyImaging f;
    f.pass = pi;
    f.target = p.target;
    const Eigen::Vector3d& site = sites[p.target];
    const Instant rise = std::max(p.rise, start), set = std::min(p.set, stop);
    const Instant culm = std::clamp(p.culmination, rise, set);
    f.min_off_nadir_rad = geo.offNadir(culm, site);
    const std::string tname = targets[p.target].name;
    if (f.min_off_nadir_rad > limit) {
      f.status = ImagingStatus::kOffNadirTooLarge;
      f.reason = fmt("smallest off-nadir angle %.2f deg exceeds the limit %.2f deg", f.min_off_nadir_rad * kRad2Deg,
                     limit * kRad2Deg);
      plan.flybys.push_back(std::move(f));
      continue;
    }
    // 1. off-nadir window, Brent on eta(t) - limit each side of the culmination
    auto g = [&](double dt) { return geo.offNadir(culm + Duration::seconds(dt), site) - limit; };
    const double gc = g(0.0);
    const double d_rise = (rise - culm).toSeconds(), d_set = (set - culm).toSeconds();
    const double g_rise = g(d_rise), g_set = g(d_set);
    const double w0 = g_rise <= 0.0 ? d_rise : math::findRoot(g, d_rise, 0.0, g_rise, gc, kTimeTolS);
    const double w1 = g_set <= 0.0 ? d_set : math::findRoot(g, 0.0, d_set, gc, g_set, kTimeTolS);
    f.has_window = true;
    f.window_start = culm + Duration::seconds(w0);
    f.window_end = culm + Duration::seconds(w1);
    // 2. desired image window
    Instant ds = f.window_start, de = f.window_end;
    if (config.image_duration_s > 0.0) {
      ds = std::max(ds, culm - Duration::seconds(0.5 * config.image_duration_s));
      de = std::min(de, culm + Duration::seconds(0.5 * config.image_duration_s));
    }
    if ((de - ds).toSeconds() < config.min_image_s) {
      f.status = ImagingStatus::kWindowTooShort;
      f.reason = fmt("image window within the off-nadir limit is %.1f s, shorter than min_image_s %.1f s",
                     (de - ds).toSeconds(), config.min_image_s);
      plan.flybys.push_back(std::move(f));
      continue;
    }
    // 3. the earliest image start the slew allows
    const Instant latest = de - Duration::seconds(config.min_image_s);
    const Instant lo = std::max(ds, free_at);
    // the slew ends on the tracking attitude at its own end (t - settle):
    // the settle margin is flown tracking the target (see the header)
    auto planned = [&](const Instant& t) {
      const attitude::Quaternion q_img = geo.targetAttitude(t - Duration::seconds(config.settle_s), site);
      return at_rest ? slewFromRest(t, q_img) : slewFrom(q_free, t, q_img);
    };
    if (latest < lo) {
      f.status = ImagingStatus::kOverlapsTarget;
      f.conflicting_flyby = last_imaged;
      f.reason = "overlaps the image of " + (last_imaged ? targets[plan.flybys[*last_imaged].target].name : std::string("?")) +
                 fmt(" (ends %.1f s before this window does; min_image_s %.1f s)", (de - free_at).toSeconds(),
                     config.min_image_s);
      plan.flybys.push_back(std::move(f));
      continue;
    }
    std::optional<Instant> fit;
    Instant prev_t = lo;
    bool first = true;
    for (Instant t = lo;; t = t + Duration::seconds(config.search_step_s)) {
      if (t > latest) t = latest;
      if (planned(t).fitsAfter(free_at)) {
        if (first) {
          fit = t;
        } else {  // bisection between prev_t (fails) and t (fits)
          double a = 0.0, b = (t - prev_t).toSeconds();
          while (b - a > kTimeTolS) {
            const double m = 0.5 * (a + b);
            if (planned(prev_t + Duration::seconds(m)).fitsAfter(free_at)) b = m;
            else a = m;
          }
          fit = prev_t + Duration::seconds(b);
        }
        break;
      }
      first = false;
      prev_t = t;
      if (!(t < latest)) break;
    }
    if (!fit) {
      const PlannedSlew ps = planned(latest);
      f.status = ImagingStatus::kSlewTooLong;
      f.slew = SlewRecord{at_rest, at_rest ? std::nullopt : last_imaged, ps.start, ps.start + Duration::seconds(ps.slew.duration()), ps.slew};
      f.reason = fmt("slew of %.1f deg takes %.1f s", ps.slew.angle() * kRad2Deg, ps.slew.duration()) +
                 fmt(" but only %.1f s are free before the last useful image start (settle %.1f s)",
                     std::max(0.0, (latest - free_at).toSeconds()), config.settle_s);
      plan.flybys.push_back(std::move(f));
      continue;
    }
    const Instant t_img = *fit;
    const attitude::Quaternion q_img = geo.targetAttitude(t_img - Duration::seconds(config.settle_s), site);
    const std::size_t idx = plan.flybys.size();
    // 4. timeline up to the image: rest between images when both slews fit
    bool via_rest = at_rest;
    PlannedSlew ps = planned(t_img);
    if (!at_rest && config.return_to_rest) {
      const EigenaxisSlew back = slewToRest(q_free, free_at);
      const Instant rest_from = free_at + Duration::seconds(back.duration());
      const PlannedSlew out = slewFromRest(t_img, q_img);
      if (out.fitsAfter(rest_from)) {
        AttitudeSegment b;
        b.kind = SegmentKind::kSlew;
        b.start = free_at;
        b.end = rest_from;
        b.slew = back;
        push(b);
        via_rest = true;
        ps = out;
      }
    }
    if (via_rest) {
      push(seg(SegmentKind::kRest, cursor, ps.start));
    } else {
      AttitudeSegment h = seg(SegmentKind::kHold, cursor, ps.start);
      h.flyby = *last_imaged;
      h.hold = q_free;
      push(h);
    }
    AttitudeSegment s = seg(SegmentKind::kSlew, ps.start, ps.start + Duration::seconds(ps.slew.duration()));
    s.slew = ps.slew;
    push(s);
    AttitudeSegment settle = seg(SegmentKind::kTrack, cursor, t_img);  // settle margin: already tracking
    settle.flyby = idx;
    push(settle);
    AttitudeSegment tr = seg(SegmentKind::kTrack, t_img, de);
    tr.flyby = idx;
    push(tr);

    f.status = ImagingStatus::kImageable;
    f.slew = SlewRecord{via_rest, via_rest ? std::nullopt : last_imaged, ps.start,
                        ps.start + Duration::seconds(ps.slew.duration()), ps.slew};
    f.image_start = t_img;
    f.image_end = de;
    plan.image_seconds += (de - t_img).toSeconds();
    ++plan.imageable;
    plan.flybys.push_back(std::move(f));
    last_imaged = idx;
    free_at = de;
    q_free = geo.targetAttitude(de, site);
    at_rest = false;
  }
  // After the last image: back to rest if it fits, else hold.
  if (!at_rest) {
    const EigenaxisSlew back = slewToRest(q_free, free_at);
    if (free_at + Duration::seconds(back.duration()) <= stop) {
      AttitudeSegment b = seg(SegmentKind::kSlew, free_at, free_at + Duration::seconds(back.duration()));
      b.slew = back;
      push(b);
      push(seg(SegmentKind::kRest, cursor, stop));
    } else {
      AttitudeSegment h = seg(SegmentKind::kHold, cursor, stop);
      h.flyby = *last_imaged;
      h.hold = q_free;
      push(h);
    }
  } else {
    push(seg(SegmentKind::kRest, cursor, stop));
  }
  return plan;
}

namespace {

attitude::Quaternion segmentAttitude(const PointingGeometry& geo, const ImagingPlan& plan, std::span<const Target> targets,
                                     const AttitudeSegment& s, const Instant& t) {
  switch (s.kind) {
    case SegmentKind::kRest: return geo.restAttitude(t);
    case SegmentKind::kHold: return s.hold;
    case SegmentKind::kSlew: return s.slew.attitudeAt((t - s.start).toSeconds());
    case SegmentKind::kTrack: return geo.targetAttitude(t, geodeticToItrf(targets[plan.flybys[s.flyby].target].site));
  }
  return s.hold;
}

AttitudeSample sampleSegment(const PointingGeometry& geo, const ImagingPlan& plan, std::span<const Target> targets,
                             const AttitudeSegment& s, const Instant& t) {
  AttitudeSample a;
  a.t = t;
  a.kind = s.kind;
  a.q_BN = segmentAttitude(geo, plan, targets, s, t);
  if (s.kind == SegmentKind::kSlew) {
    a.omega_BN_B = s.slew.rateAt((t - s.start).toSeconds());
  } else if (s.kind == SegmentKind::kRest || s.kind == SegmentKind::kTrack) {
    // q(t + h) (x) q(t - h)^-1 = exp(-omega 2h) (quaternion.h kinematics)
    // (one-sided at the plan's ends: the ephemeris may end there)
    constexpr double h = 0.5;
    const Instant tp = std::min(t + Duration::seconds(h), plan.stop), tm = std::max(t - Duration::seconds(h), plan.start);
    const double span = (tp - tm).toSeconds();
    if (span > 0.0) {
      const attitude::Quaternion qp = segmentAttitude(geo, plan, targets, s, tp);
      const attitude::Quaternion qm = segmentAttitude(geo, plan, targets, s, tm);
      a.omega_BN_B = -attitude::rotationVector(qp * qm.conjugate()) / span;
    }
  }
  return a;
}

const AttitudeSegment& segmentAt(const ImagingPlan& plan, const Instant& t) {
  if (plan.timeline.empty()) throw Error(ErrorCode::kInvalidArgument, "empty imaging plan");
  // last segment with start <= t (segments are contiguous and ordered)
  auto it = std::upper_bound(plan.timeline.begin(), plan.timeline.end(), t,
                             [](const Instant& x, const AttitudeSegment& s) { return x < s.start; });
  if (it == plan.timeline.begin()) return plan.timeline.front();
  --it;
  // a zero-length slew at the same start as the next segment: prefer the later
  return *it;
}

}  // namespace

AttitudeSample attitudeAt(const PointingGeometry& geo, const ImagingPlan& plan, std::span<const Target> targets,
                          const Instant& t) {
  if (t < plan.start || t > plan.stop) {
    throw Error(ErrorCode::kOutOfRange, "instant outside the imaging plan", {.field = "t", .got = t.toIso8601(3)});
  }
  return sampleSegment(geo, plan, targets, segmentAt(plan, t), t);
}

std::vector<AttitudeSample> sampleAttitude(const PointingGeometry& geo, const ImagingPlan& plan,
                                           std::span<const Target> targets, double step_s) {
  if (!(step_s > 0.0)) throw Error(ErrorCode::kInvalidArgument, "sample step must be > 0", {.field = "step_s"});
  std::vector<Instant> times;
  const double span = (plan.stop - plan.start).toSeconds();
  for (long long k = 0; static_cast<double>(k) * step_s < span; ++k) times.push_back(plan.start + Duration::seconds(static_cast<double>(k) * step_s));
  for (const AttitudeSegment& s : plan.timeline) times.push_back(s.start);
  times.push_back(plan.stop);
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end(), [](const Instant& a, const Instant& b) {
                return std::abs((a - b).toSeconds()) < 1e-6;
              }), times.end());
  std::vector<AttitudeSample> out;
  out.reserve(times.size());
  for (const Instant& t : times) out.push_back(sampleSegment(geo, plan, targets, segmentAt(plan, t), t));
  return out;
}

}  // namespace ogns::imaging
