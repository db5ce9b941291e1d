#pragma once
// The packed form of one observation epoch, as stored in obs_epochs.data.
//
// Layout (version 1, little-endian):
//   u8  version (1)
//   i64 whole seconds since the GPS epoch  | the exact Instant (Duration's
//   f64 fraction of a second in [0, 1)     | whole + fraction), so a read-back
//                                          | time tag is bit-identical
//   u8  stride (slots per satellite, <= 255)
//   u16 satellite count
//   per satellite: u8 system letter, u8 PRN
//   per satellite: presence mask of ceil(stride/8) bytes (bit j = slot j),
//                  then for each present slot in order: f64 value (IEEE-754,
//                  bit-exact), u8 LLI (bits 0-3) | SSI (bits 4-7)
// A slot is present when its value is not blank (NaN) or it carries an LLI
// or SSI. About 9.3 bytes per observation (GRACE-A: ~0.45 kB per epoch of
// 10 satellites x 5 types) against 24 in ObsValue; no general-purpose
// compression (decoding a day must stay well under 100 ms).
// The epoch's flag and receiver clock offset live in their own columns.

#include <cstddef>
#include <vector>

#include "core/gnss/observation.h"

namespace ogns::storage {

inline constexpr unsigned char kObsEpochCodecVersion = 1;

// Appends nothing: `out` is replaced by the packed epoch (capacity kept).
// Throws Error(kInvalidArgument) for a stride above 255 or more than 65535 satellites.
void packObservationEpoch(const ObservationEpoch& epoch, std::vector<unsigned char>& out);

// Decodes into `out` (reused: capacity kept). Sets t, stride, satellites and
// values; flag and clock offset are left to the caller (columns). Throws
// Error(kDatabase) naming the problem for a truncated or unknown blob.
void unpackObservationEpoch(const unsigned char* data, std::size_t size, ObservationEpoch& out);

}  // namespace ogns::storage
