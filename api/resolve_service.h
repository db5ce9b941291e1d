#pragma once
// Shared request helpers of the OD-run, flyby and schedule routes: naming a
// satellite or target the way operators do (id, name, NORAD id) and
// checking time windows, each failure a 4xx that says what to send.

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "core/time/instant.h"
#include "storage/database.h"
#include "storage/satellite_store.h"
#include "storage/target_store.h"

namespace ogns::api {

// A JSON integer is the satellites-table id; a string is the name, or the
// NORAD id when all digits. Throws Error(kNotFound) naming `field`.
storage::SatelliteRecord resolveSatellite(storage::Database& db, const nlohmann::json& value, const char* field);
storage::SatelliteRecord resolveSatelliteText(storage::Database& db, const std::string& text, const char* field);
// Targets by id (integer or digits) or name; Error(kNotFound) naming the missing one.
std::vector<storage::TargetRecord> resolveTargets(storage::Database& db, const std::vector<std::string>& names,
                                                  const char* field);
std::vector<std::string> splitList(const std::string& text);  // "a,b , c" -> {"a", "b", "c"}

// start < end and end - start <= max_s: Error(kInvalidArgument) naming `field`.
void checkWindow(const Instant& start, const Instant& end, double max_s, const char* field);

}  // namespace ogns::api
