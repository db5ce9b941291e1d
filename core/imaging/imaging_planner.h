#pragma once
// The imaging plan of one satellite over a list of flybys (issue 16):
// which flybys can be imaged, the slews between them and the attitude
// profile, sampled.
//
// Per flyby (a Pass of the exact event search, core/flyby/exact_predictor.h),
// in order of rise:
//  1. Off-nadir window: the part of the pass where the target's off-nadir
//     angle is <= max_off_nadir (roots of off-nadir(t) - limit on each side
//     of the culmination by Brent to 1 ms; the off-nadir angle is smallest
//     near the culmination, sin(eta) = (R/r) cos(el)). None: "off-nadir too
//     large" with the smallest off-nadir angle.
//  2. Desired image window: the off-nadir window, or, when image_duration_s
//     > 0, that long centred on the culmination and clipped to it. Shorter
//     than min_image_s: "window too short".
//  3. Slew: minimum-time rest-to-rest eigenaxis slew (slew.h) from the
//     attitude held at the end of the previous image (or from the rest
//     attitude before the first image) to the target-pointing attitude at
//     the image start. The image start is the earliest t >= the desired
//     start such that the slew fits: t - settle - T(t) >= the end of the
//     previous image, with T(t) the slew time to the attitude at t (scanned
//     at 1 s, refined by bisection to 1 ms). No such t leaving min_image_s:
//     "overlaps <target>" when the previous image itself runs to within
//     min_image_s of the desired end, else "slew too long".
//  4. Between two images the satellite returns to rest when the slew back
//     and the slew out from rest (the latter starting from the rest
//     attitude at its own start) both fit before the planned image start;
//     otherwise it holds the previous image's final attitude and slews
//     directly. The rest attitude before a slew from rest is taken at that
//     slew's start (solved by fixed-point iteration on T).
//  5. Settle margin: the slew ends on the target-pointing attitude at
//     t_img - settle_s and the profile TRACKS the target from there (a
//     kTrack segment of settle_s before the image). A rest-to-rest slew ends
//     at zero rate while tracking needs up to ~1 deg/s (LEO overhead pass):
//     the attitude is continuous at the slew end, the rate steps there, and
//     the controller has settle_s to converge on the moving target before the
//     image window opens (plan_flythrough.h flies it through the wheel
//     dynamics; 5 s suffice for 0.5 deg on the GRACE-A day, bench/RESULTS.md).
//     The imageable test and the achieved image window include this margin.
// Modelling limits: slews are rest-to-rest (the tracking rate at the end
// of an image and at the start of the next, and the orbit rate of the
// nadir attitude, are not matched: the settle margin absorbs the rate step);
// the imaged flybys are chosen greedily in order of rise (the earlier flyby
// wins an overlap).
// Profile level: during an image window the attitude IS the target-pointing
// attitude (pointing.h), so the boresight is on the target to rounding.

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/flyby/pass.h"
#include "core/flyby/target.h"
#include "core/imaging/pointing.h"
#include "core/imaging/slew.h"

namespace ogns::imaging {

struct ImagingConfig {
  PointingConfig pointing;
  AgilityConfig agility;
  double max_off_nadir_rad = 45.0 * 3.14159265358979323846 / 180.0;  // off-nadir limit [rad]
  double min_image_s = 10.0;        // shortest useful image [s]
  double image_duration_s = 0.0;    // 0: image the whole off-nadir window [s]
  double settle_s = 5.0;            // tracking after each slew before imaging (point 5 above) [s]
  bool return_to_rest = true;       // rest (nadir) between images when both slews fit
  double search_step_s = 1.0;       // scan step of the slew-fit search [s]
};

// Error(kInvalidArgument) naming the field (pointing, agility, the limits).
void validateImagingConfig(const ImagingConfig& c);

enum class ImagingStatus { kImageable, kOffNadirTooLarge, kWindowTooShort, kSlewTooLong, kOverlapsTarget };
const char* imagingStatusName(ImagingStatus s);  // "imageable", "off_nadir_too_large", ...

struct SlewRecord {
  bool from_rest = true;            // else from the previous image's final attitude
  std::optional<std::size_t> from_flyby;  // index into ImagingPlan::flybys
  Instant start, end;
  EigenaxisSlew slew;
  double peakRate() const { return slew.profile().peak_rate_radps; }
  double peakAccel() const { return slew.angle() > 0.0 ? slew.profile().accel_radps2 : 0.0; }
};

struct FlybyImaging {
  std::size_t pass = 0;             // index into the passes given to planImaging
  std::size_t target = 0;           // index into the targets
  ImagingStatus status = ImagingStatus::kImageable;
  std::string reason;               // human-readable, empty when imageable
  std::optional<std::size_t> conflicting_flyby;  // kOverlapsTarget: the imaged flyby in the way
  double min_off_nadir_rad = 0.0;   // at the culmination
  bool has_window = false;          // off-nadir window exists
  Instant window_start, window_end; // off-nadir-limited part of the pass
  std::optional<SlewRecord> slew;   // the planned slew (imageable) or the one that did not fit
  Instant image_start, image_end;   // achieved image window (imageable only)
  double imageSeconds() const { return status == ImagingStatus::kImageable ? (image_end - image_start).toSeconds() : 0.0; }
};

enum class SegmentKind { kRest, kHold, kSlew, kTrack };
const char* segmentKindName(SegmentKind k);  // "rest", "hold", "slew", "track"

struct AttitudeSegment {
  SegmentKind kind = SegmentKind::kRest;
  Instant start, end;
  std::size_t flyby = 0;            // kTrack: the flyby imaged; kHold: the flyby whose final attitude is held
  EigenaxisSlew slew;               // kSlew
  attitude::Quaternion hold = attitude::Quaternion::Identity();  // kHold
};

struct ImagingPlan {
  Instant start, stop;
  ImagingConfig config;
  std::vector<FlybyImaging> flybys;      // in order of rise
  std::vector<AttitudeSegment> timeline; // contiguous from start to stop
  std::size_t imageable = 0;
  double image_seconds = 0.0;
};

// Plans over [start, stop] (passes outside are ignored; a pass cut by the
// horizon is used as cut). The ephemeris must cover [start, stop].
ImagingPlan planImaging(const PointingGeometry& geometry, std::span<const Pass> passes, std::span<const Target> targets,
                        const Instant& start, const Instant& stop, const ImagingConfig& config);

struct AttitudeSample {
  Instant t;
  attitude::Quaternion q_BN;
  Eigen::Vector3d omega_BN_B = Eigen::Vector3d::Zero();  // [rad/s]: slews analytic, tracking/rest by central difference of q (0.5 s)
  SegmentKind kind = SegmentKind::kRest;
};

// The commanded attitude at t in [plan.start, plan.stop].
AttitudeSample attitudeAt(const PointingGeometry& geometry, const ImagingPlan& plan, std::span<const Target> targets,
                          const Instant& t);
// Samples every step_s from start to stop, plus every segment boundary.
std::vector<AttitudeSample> sampleAttitude(const PointingGeometry& geometry, const ImagingPlan& plan,
                                           std::span<const Target> targets, double step_s);

}  // namespace ogns::imaging
