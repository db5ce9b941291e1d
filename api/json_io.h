#pragma once
// JSON request parsing with strict, named validation errors, and response
// helpers. Every problem becomes ogns::Error(kInvalidArgument) with the JSON
// member as `field`, so the client gets a 400 that says what to fix.
// Unknown members are rejected (a typo such as "min_elevation" must not be
// silently ignored).

#include <nlohmann/json.hpp>

#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>

#include "api/http.h"
#include "core/time/instant.h"

namespace ogns::api {

using Json = nlohmann::json;

// Parses a request body as a JSON object (400 on malformed JSON, naming the
// byte offset; 415-like 400 when it is not an object).
Json parseJsonObject(const Request& req);
// Rejects members not in `allowed`.
// True when the field is present with the value null ("clear this value").
bool explicitNull(const Json& j, const char* field);
void rejectUnknownFields(const Json& j, std::initializer_list<const char*> allowed);

std::string requireString(const Json& j, const char* field, std::size_t max_len = 200);
std::optional<std::string> optionalString(const Json& j, const char* field, std::size_t max_len = 200);
double requireNumber(const Json& j, const char* field, double min, double max);
std::optional<double> optionalNumber(const Json& j, const char* field, double min, double max);
std::int64_t requireInteger(const Json& j, const char* field, std::int64_t min, std::int64_t max);
std::optional<std::int64_t> optionalInteger(const Json& j, const char* field, std::int64_t min, std::int64_t max);
std::optional<bool> optionalBool(const Json& j, const char* field);
Instant requireTime(const Json& j, const char* field);
std::optional<Instant> optionalTime(const Json& j, const char* field);

// Path / query parameters.
std::int64_t pathId(const std::string& text, const char* name);
std::optional<std::int64_t> queryInteger(const Request& req, const char* name, std::int64_t min, std::int64_t max);
std::optional<Instant> queryTime(const Request& req, const char* name);

// ?after=<cursor>&limit=N (1..1000, default 100).
struct PageParams {
  std::int64_t after_id = 0;
  int limit = 100;
};
PageParams pageParams(const Request& req);

Response jsonResponse(const Json& body, int status = 200);
// {"items": [...], "next": "<cursor>" | null}
Response pageResponse(Json items, const std::optional<std::int64_t>& next_after_id);

}  // namespace ogns::api
