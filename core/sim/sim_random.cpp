#include "core/sim/sim_random.h"

#include <cmath>
#include <numbers>

namespace ogns::sim {

std::uint64_t splitMix64(std::uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

SimRandom::SimRandom(std::uint64_t seed, SimStream stream, std::uint64_t index) {
  const std::uint64_t s = splitMix64(splitMix64(splitMix64(seed) ^ static_cast<std::uint64_t>(stream)) ^ index);
  engine_.seed(s);
}

double SimRandom::uniform() {
  return static_cast<double>(engine_() >> 11) * 0x1.0p-53;
}

double SimRandom::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  const double u1 = 1.0 - uniform();  // (0, 1]: log(u1) is finite
  const double u2 = uniform();
  const double r = std::sqrt(-2.0 * std::log(u1));
  const double th = 2.0 * std::numbers::pi * u2;
  spare_ = r * std::sin(th);
  has_spare_ = true;
  return r * std::cos(th);
}

std::int64_t SimRandom::uniformInt(std::int64_t lo, std::int64_t hi) {
  if (hi <= lo) return lo;
  const std::uint64_t range = static_cast<std::uint64_t>(hi - lo) + 1u;
  if (range == 0) return static_cast<std::int64_t>(engine_());  // the whole 64-bit range
  const std::uint64_t limit = UINT64_MAX - UINT64_MAX % range;
  std::uint64_t x = engine_();
  while (x >= limit) x = engine_();
  return lo + static_cast<std::int64_t>(x % range);
}

GaussMarkov::GaussMarkov(double tau_s, SimRandom rng) : tau_s_(tau_s), rng_(rng) { x_ = rng_.normal(); }

double GaussMarkov::step(double dt_s) {
  if (!(dt_s > 0.0)) return x_;
  const double phi = std::exp(-dt_s / tau_s_);
  x_ = phi * x_ + std::sqrt(1.0 - phi * phi) * rng_.normal();
  return x_;
}

}  // namespace ogns::sim
