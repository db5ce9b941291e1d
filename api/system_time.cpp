#include "api/system_time.h"

#include <ctime>

namespace ogns::api {

Instant instantFromSystemClock(std::chrono::system_clock::time_point tp) {
  const auto secs = std::chrono::floor<std::chrono::seconds>(tp);
  const double frac = std::chrono::duration<double>(tp - secs).count();
  const std::time_t t = std::chrono::system_clock::to_time_t(secs);
  std::tm utc{};
  gmtime_r(&t, &utc);
  return Instant::fromUtc(utc.tm_year + 1900, utc.tm_mon + 1, utc.tm_mday, utc.tm_hour, utc.tm_min,
                          static_cast<double>(utc.tm_sec) + frac);
}

}  // namespace ogns::api
