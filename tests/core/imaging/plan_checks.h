#pragma once
// TEST-ONLY: the properties every imaging plan must have (issue 16 "done
// when"): each slew within its eigenaxis limits (seed 000 Eq. 5.17-5.18)
// and fitted between the previous image and the image start (settle
// included); each imageable flyby's boresight on the target at the profile
// level (to 1e-7 rad: acos near 1 resolves ~1e-8 rad); off-nadir window
// edges on the limit; a contiguous timeline. The worst pointing error
// over all image windows [rad] goes to *worst_pointing_rad.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <optional>
#include <span>

#include "core/flyby/pass.h"
#include "core/flyby/target.h"
#include "core/frames/geodetic.h"
#include "core/imaging/imaging_planner.h"

namespace ogns::test {

using namespace ogns::imaging;

inline void checkImagingPlan(const PointingGeometry& geo, const ImagingPlan& plan, std::span<const Pass> passes,
                             std::span<const Target> targets, double* worst_pointing_rad = nullptr) {
  if (worst_pointing_rad) *worst_pointing_rad = 0.0;
  const ImagingConfig& c = plan.config;
  // contiguous timeline
  ASSERT_FALSE(plan.timeline.empty());
  EXPECT_NEAR((plan.timeline.front().start - plan.start).toSeconds(), 0.0, 1e-9);
  EXPECT_NEAR((plan.timeline.back().end - plan.stop).toSeconds(), 0.0, 1e-9);
  for (std::size_t k = 1; k < plan.timeline.size(); ++k) {
    EXPECT_NEAR((plan.timeline[k].start - plan.timeline[k - 1].end).toSeconds(), 0.0, 1e-6) << k;
  }
  for (const AttitudeSegment& s : plan.timeline) {
    if (s.kind != SegmentKind::kSlew) continue;
    const SlewLimits l = slewLimitsAboutAxis(c.agility, s.slew.axis());
    EXPECT_LE(s.slew.profile().peak_rate_radps, l.max_rate_radps * (1 + 1e-12));
    EXPECT_LE(s.slew.profile().accel_radps2, l.max_accel_radps2 * (1 + 1e-12));
    EXPECT_NEAR((s.end - s.start).toSeconds(), s.slew.duration(), 1e-6);
  }
  std::optional<Instant> prev_end;
  for (const FlybyImaging& f : plan.flybys) {
    const Pass& p = passes[f.pass];
    if (f.status != ImagingStatus::kImageable) {
      EXPECT_FALSE(f.reason.empty());
      continue;
    }
    ASSERT_TRUE(f.slew.has_value());
    const SlewRecord& s = *f.slew;
    const SlewLimits l = slewLimitsAboutAxis(c.agility, s.slew.axis());
    EXPECT_LE(s.peakRate(), l.max_rate_radps * (1 + 1e-12));
    EXPECT_LE(s.peakAccel(), l.max_accel_radps2 * (1 + 1e-12));
    EXPECT_LE((s.end - f.image_start).toSeconds() + c.settle_s, 1e-6);
    if (prev_end) {
      EXPECT_GE((s.start - *prev_end).toSeconds(), -1e-6);
    }
    EXPECT_GE((f.image_start - p.rise).toSeconds(), -1e-6);
    EXPECT_LE((f.image_end - p.set).toSeconds(), 1e-6);
    EXPECT_GE(f.imageSeconds(), c.min_image_s - 1e-6);
    const Eigen::Vector3d site = geodeticToItrf(targets[f.target].site);
    // off-nadir window edges on the limit (where not the pass edge)
    if (f.window_start > p.rise) {
      EXPECT_NEAR(geo.offNadir(f.window_start, site), c.max_off_nadir_rad, 1e-5);
    }
    EXPECT_LE(geo.offNadir(f.image_start, site), c.max_off_nadir_rad + 1e-5);
    EXPECT_LE(geo.offNadir(f.image_end, site), c.max_off_nadir_rad + 1e-5);
    // slew ends on the tracking attitude settle_s before the image start
    // (the settle margin is flown tracking)
    EXPECT_LT(attitude::errorAngle(s.slew.attitudeAt(s.slew.duration()),
                                   geo.targetAttitude(f.image_start - Duration::seconds(c.settle_s), site)),
              1e-9);
    // profile level: boresight on the target through the image window
    double worst = 0.0;
    const double T = f.imageSeconds();
    for (int k = 0; k <= 20; ++k) {
      const Instant t = f.image_start + Duration::seconds(k < 20 ? T * k / 20.0 : T - 1e-3);  // the next segment starts at the end
      const AttitudeSample a = attitudeAt(geo, plan, targets, t);
      EXPECT_EQ(a.kind, SegmentKind::kTrack);
      const SatelliteGeometry g = geo.at(t);
      const Eigen::Vector3d boresight_N = a.q_BN.conjugate() * c.pointing.boresight_B.normalized();
      worst = std::max(worst, std::acos(std::min(1.0, boresight_N.dot(geo.lineOfSight(g, site)))));
    }
    EXPECT_LT(worst, 1e-7) << targets[f.target].name;  // acos near 1 resolves ~1e-8 rad
    if (worst_pointing_rad) *worst_pointing_rad = std::max(*worst_pointing_rad, worst);
    prev_end = f.image_end;
  }
}

}  // namespace ogns::test
