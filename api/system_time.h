#pragma once
// The system clock as an Instant. Unix time counts no leap seconds, so it is
// read as a UTC calendar reading (gmtime) and converted from there; adding
// Unix seconds to 1970-01-01 would be off by the leap seconds since 1972
// (37 s in 2017-) and put "yesterday" on the wrong side of midnight.

#include <chrono>

#include "core/time/instant.h"

namespace ogns::api {

Instant instantFromSystemClock(std::chrono::system_clock::time_point tp);
inline Instant systemNow() { return instantFromSystemClock(std::chrono::system_clock::now()); }

}  // namespace ogns::api
