#include "api/json_io.h"

#include <cmath>

#include "core/error.h"

namespace ogns::api {

namespace {
[[noreturn]] void bad(const char* field, const std::string& msg, const std::string& expected = {},
                      const std::string& got = {}) {
  throw Error(ErrorCode::kInvalidArgument, msg, {.field = field, .expected = expected, .got = got.substr(0, 80)});
}
// The field's value, nullptr when absent. An explicit null is refused here:
// fields that accept null (to clear a value) test explicitNull() first.
const Json* member(const Json& j, const char* field) {
  auto it = j.find(field);
  if (it == j.end()) return nullptr;
  if (it->is_null()) bad(field, "null is not allowed for this field: omit it to keep its default", "a value", "null");
  return &*it;
}

// nlohmann::json keeps the last of repeated names silently; RFC 8259 section 4
// leaves the behaviour to the implementation, so we refuse the request
// rather than guess which value the client meant.
struct DuplicateKeyCheck {
  std::vector<std::vector<std::string>> open_objects;
  bool operator()(int /*depth*/, Json::parse_event_t event, Json& parsed) {
    switch (event) {
      case Json::parse_event_t::object_start: open_objects.emplace_back(); break;
      case Json::parse_event_t::object_end: open_objects.pop_back(); break;
      case Json::parse_event_t::key: {
        auto& keys = open_objects.back();
        const std::string& k = parsed.get_ref<const std::string&>();
        for (const std::string& seen : keys)
          if (seen == k) bad("body", "field '" + k + "' appears twice in one object", "unique field names", k);
        keys.push_back(k);
        break;
      }
      default: break;
    }
    return true;
  }
};
}  // namespace

Json parseJsonObject(const Request& req) {
  if (req.body.empty()) bad("body", "request body is empty; send a JSON object", "JSON object");
  Json j;
  try {
    j = Json::parse(req.body, DuplicateKeyCheck{});
  } catch (const Json::parse_error& e) {
    bad("body", "malformed JSON at byte " + std::to_string(e.byte), "JSON object", req.body.substr(0, 40));
  } catch (const Json::exception& e) {  // e.g. out_of_range for 1e400
    bad("body", std::string("unusable JSON: ") + e.what(), "JSON object with finite numbers", req.body.substr(0, 40));
  }
  if (!j.is_object()) bad("body", "request body must be a JSON object", "JSON object", std::string(j.type_name()));
  return j;
}

bool explicitNull(const Json& j, const char* field) {
  auto it = j.find(field);
  return it != j.end() && it->is_null();
}

void rejectUnknownFields(const Json& j, std::initializer_list<const char*> allowed) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    bool ok = false;
    for (const char* a : allowed) ok = ok || it.key() == a;
    if (!ok) {
      std::string list;
      for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
      bad("body", "unknown field '" + it.key() + "'", list, it.key());
    }
  }
}

std::optional<std::string> optionalString(const Json& j, const char* field, std::size_t max_len) {
  const Json* v = member(j, field);
  if (!v) return std::nullopt;
  if (!v->is_string()) bad(field, "must be a string", "string", v->dump());
  const auto& s = v->get_ref<const std::string&>();
  if (s.empty() || s.size() > max_len) bad(field, "must be 1.." + std::to_string(max_len) + " characters");
  for (unsigned char c : s)
    if (c < 0x20) bad(field, "must not contain control characters");
  return s;
}

std::string requireString(const Json& j, const char* field, std::size_t max_len) {
  auto s = optionalString(j, field, max_len);
  if (!s) bad(field, "is required", "string");
  return *s;
}

std::optional<double> optionalNumber(const Json& j, const char* field, double min, double max) {
  const Json* v = member(j, field);
  if (!v) return std::nullopt;
  if (!v->is_number()) bad(field, "must be a number", "number", v->dump());
  const double d = v->get<double>();
  if (!std::isfinite(d) || d < min || d > max) {
    bad(field, "out of range", "[" + Json(min).dump() + ", " + Json(max).dump() + "]", v->dump());
  }
  return d;
}

double requireNumber(const Json& j, const char* field, double min, double max) {
  auto d = optionalNumber(j, field, min, max);
  if (!d) bad(field, "is required", "number");
  return *d;
}

std::optional<std::int64_t> optionalInteger(const Json& j, const char* field, std::int64_t min, std::int64_t max) {
  const Json* v = member(j, field);
  if (!v) return std::nullopt;
  if (!v->is_number_integer()) bad(field, "must be an integer", "integer", v->dump());
  if (v->is_number_unsigned() && v->get<std::uint64_t>() > static_cast<std::uint64_t>(INT64_MAX))
    bad(field, "out of range", "[" + std::to_string(min) + ", " + std::to_string(max) + "]", v->dump());
  const auto i = v->get<std::int64_t>();
  if (i < min || i > max) bad(field, "out of range", "[" + std::to_string(min) + ", " + std::to_string(max) + "]", v->dump());
  return i;
}

std::int64_t requireInteger(const Json& j, const char* field, std::int64_t min, std::int64_t max) {
  auto i = optionalInteger(j, field, min, max);
  if (!i) bad(field, "is required", "integer");
  return *i;
}

std::optional<bool> optionalBool(const Json& j, const char* field) {
  const Json* v = member(j, field);
  if (!v) return std::nullopt;
  if (!v->is_boolean()) bad(field, "must be true or false", "boolean", v->dump());
  return v->get<bool>();
}

std::optional<Instant> optionalTime(const Json& j, const char* field) {
  const Json* v = member(j, field);
  if (!v) return std::nullopt;
  if (!v->is_string()) bad(field, "must be an ISO 8601 UTC time string", "\"2007-03-21T00:00:00Z\"", v->dump());
  try {
    return Instant::parseIso8601(v->get_ref<const std::string&>());
  } catch (const Error& e) {
    bad(field, e.message(), "\"2007-03-21T00:00:00Z\"", v->get_ref<const std::string&>());
  }
}

Instant requireTime(const Json& j, const char* field) {
  auto t = optionalTime(j, field);
  if (!t) bad(field, "is required", "ISO 8601 UTC time");
  return *t;
}

std::int64_t pathId(const std::string& text, const char* name) {
  if (text.empty() || text.size() > 18) bad(name, "must be a positive integer id", "1..", text);
  std::int64_t v = 0;
  for (char c : text) {
    if (c < '0' || c > '9') bad(name, "must be a positive integer id", "1..", text);
    v = v * 10 + (c - '0');
  }
  if (v <= 0) bad(name, "must be a positive integer id", "1..", text);
  return v;
}

std::optional<std::int64_t> queryInteger(const Request& req, const char* name, std::int64_t min, std::int64_t max) {
  const std::string* s = req.param(name);
  if (!s) return std::nullopt;
  if (s->empty() || s->size() > 19) bad(name, "must be an integer", "integer", *s);
  std::size_t pos = 0;
  long long v = 0;
  try {
    v = std::stoll(*s, &pos);
  } catch (...) {
    bad(name, "must be an integer", "integer", *s);
  }
  if (pos != s->size()) bad(name, "must be an integer", "integer", *s);
  if (v < min || v > max) bad(name, "out of range", "[" + std::to_string(min) + ", " + std::to_string(max) + "]", *s);
  return v;
}

std::optional<Instant> queryTime(const Request& req, const char* name) {
  const std::string* s = req.param(name);
  if (!s) return std::nullopt;
  try {
    return Instant::parseIso8601(*s);
  } catch (const Error& e) {
    bad(name, e.message(), "ISO 8601 UTC, e.g. 2007-03-21T00:00:00Z", *s);
  }
}

PageParams pageParams(const Request& req) {
  return {queryInteger(req, "after", 0, INT64_MAX).value_or(0),
          static_cast<int>(queryInteger(req, "limit", 1, 1000).value_or(100))};
}

Response jsonResponse(const Json& body, int status) {
  Response r;
  r.status = status;
  r.body = body.dump(-1, ' ', false, Json::error_handler_t::replace);
  return r;
}

Response pageResponse(Json items, const std::optional<std::int64_t>& next_after_id) {
  Json body = {{"items", std::move(items)}};
  body["next"] = next_after_id ? Json(std::to_string(*next_after_id)) : Json(nullptr);
  return jsonResponse(body);
}

}  // namespace ogns::api
