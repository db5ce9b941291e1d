#pragma once
// CelesTrak-style OMM JSON element sets for the inbox and source tests:
// valid, distinct by NORAD id, any count of records per file.

#include <cstdint>
#include <string>

namespace ogns::test {

// One OMM JSON object (an LEO, 97.5 deg, e = 0.001) for `norad` at `epoch`.
inline std::string ommObject(std::int64_t norad, const std::string& epoch = "2026-12-20T00:00:00") {
  return "{\"OBJECT_NAME\":\"SAT " + std::to_string(norad) + "\",\"OBJECT_ID\":\"2026-001A\",\"EPOCH\":\"" + epoch +
         "\",\"MEAN_MOTION\":15.2,\"ECCENTRICITY\":0.001,\"INCLINATION\":97.5,\"RA_OF_ASC_NODE\":10.0,"
         "\"ARG_OF_PERICENTER\":20.0,\"MEAN_ANOMALY\":30.0,\"EPHEMERIS_TYPE\":0,\"CLASSIFICATION_TYPE\":\"U\","
         "\"NORAD_CAT_ID\":" + std::to_string(norad) + ",\"ELEMENT_SET_NO\":999,\"REV_AT_EPOCH\":100,\"BSTAR\":1e-4,"
         "\"MEAN_MOTION_DOT\":1e-5,\"MEAN_MOTION_DDOT\":0}";
}

// An array of `count` objects with NORAD ids first, first+1, ...
inline std::string ommArray(std::int64_t first, int count) {
  std::string s = "[";
  for (int i = 0; i < count; ++i) {
    if (i) s += ",\n";
    s += ommObject(first + i);
  }
  return s + "]\n";
}

}  // namespace ogns::test
