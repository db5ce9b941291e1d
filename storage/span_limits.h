#pragma once
// Longest duration of the interval records of a table (fit intervals,
// flybys), kept in span_limits so that "intervals overlapping [t0, t1]" is a
// range scan on the start-time index: start in [t0 - max_span, t1] and
// end >= t0. Raised (never lowered) by the stores when they insert.

#include "storage/database.h"

namespace ogns::storage {

inline constexpr const char* kSpanGpsEphemerides = "gps_ephemerides";
inline constexpr const char* kSpanFlybys = "flybys";

// max_span_s = max(max_span_s, span_s).
void raiseSpanLimit(Database& db, const char* name, double span_s);
// The longest span recorded [s]; 0 when nothing was recorded.
double spanLimit(const Database& db, const char* name);

}  // namespace ogns::storage
