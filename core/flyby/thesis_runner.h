#pragma once
// Drives the thesis's onboard predictor (thesis_predictor.h, Algorithms
// 4.1-4.3) along any ephemeris at a fixed step, for several targets, the way
// the thesis's OGNS feeds it the navigator's estimate once per second, and
// returns its predictions as passes so they can be scored against the exact
// predictor (pass_comparison.h) or turned into a receiver schedule.
//
// Each step converts the ITRF position to geodetic coordinates
// (GeographicLib, core/frames/geodetic.h) and steps one ThesisPredictor per
// target. A prediction is the rise/set the fine predictor gave for the next
// orbit; its culmination is taken as the middle of [rise, set] and its
// maximum elevation is unknown (0): the thesis's algorithms do not give them.

#include <vector>

#include "core/flyby/ephemeris.h"
#include "core/flyby/pass.h"
#include "core/flyby/thesis_predictor.h"

namespace ogns {

struct ThesisPrediction {
  Pass pass;             // rise, set (culmination = midpoint), target index
  Instant predicted_at;  // when the prediction was complete
  bool ascending = false;
};

struct ThesisRunStats {
  std::size_t steps = 0;
  std::size_t coarse_events = 0;  // target latitude line crossings over all targets
};

// Steps at start, start + step, ... <= stop (step > 0, Error(kInvalidArgument)
// otherwise). Predictions whose rise is after `stop` are kept (they were
// made inside the span); callers clip as they need.
std::vector<ThesisPrediction> runThesisPredictor(const ItrfEphemeris& eph, const std::vector<Target>& targets,
                                                 const Instant& start, const Instant& stop, double step_s,
                                                 const ThesisPredictorConfig& config, ThesisRunStats* stats = nullptr);

// The passes of a prediction list, sorted by rise.
std::vector<Pass> passesOf(const std::vector<ThesisPrediction>& predictions);

}  // namespace ogns
