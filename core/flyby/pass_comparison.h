#pragma once
// Scoring a pass prediction against reference passes (the exact predictor on
// the truth orbit): detection rate and rise/set timing errors.
//
// Matching: a candidate pass matches a reference pass of the same target
// when their [rise, set] intervals overlap; each reference pass takes the
// overlapping candidate whose culmination is nearest (ties: the earlier),
// and each candidate is used at most once. Reference passes without a
// candidate are missed; candidates left over are false alarms.
// Timing errors are candidate - reference [s] (positive = predicted late);
// rise errors are taken only where neither pass starts at the search window
// (starts_at_window), set errors only where neither ends at it, so a pass
// cut by the window does not count as an error.

#include <cstddef>
#include <vector>

#include "core/flyby/pass.h"

namespace ogns {

struct PassMatch {
  std::size_t reference = 0;  // index into the reference passes
  long candidate = -1;        // index into the candidate passes, -1 = missed
  bool rise_valid = false, set_valid = false;
  double rise_error_s = 0.0;  // candidate rise - reference rise [s]
  double set_error_s = 0.0;   // candidate set - reference set [s]
};

// Distribution of |error| (and the signed mean) over a set of errors [s].
struct TimingStats {
  std::size_t count = 0;
  double mean_s = 0.0;        // signed mean
  double median_abs_s = 0.0;  // median of |error|
  double p95_abs_s = 0.0;     // 95th percentile of |error| (nearest rank)
  double max_abs_s = 0.0;
};
TimingStats timingStats(std::vector<double> errors_s);

struct PassComparison {
  std::vector<PassMatch> matches;  // one per reference pass, reference order
  std::size_t reference_count = 0;
  std::size_t detected = 0;
  std::size_t missed = 0;
  std::size_t false_alarms = 0;  // candidates that match no reference pass
  TimingStats rise, set, both;   // both = rise and set errors together
  double detectionRate() const { return reference_count ? double(detected) / double(reference_count) : 1.0; }
};

// Passes of every target; `target_filter` >= 0 restricts both lists to one target.
PassComparison comparePasses(const std::vector<Pass>& reference, const std::vector<Pass>& candidate,
                             long target_filter = -1);

}  // namespace ogns
