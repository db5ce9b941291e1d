#include "api/resolve_service.h"

#include "core/error.h"

namespace ogns::api {

namespace {
bool allDigits(const std::string& s) {
  return !s.empty() && s.size() <= 18 && s.find_first_not_of("0123456789") == std::string::npos;
}
}  // namespace

storage::SatelliteRecord resolveSatelliteText(storage::Database& db, const std::string& text, const char* field) {
  storage::SatelliteStore store(db);
  std::optional<storage::SatelliteRecord> s = store.findByName(text);
  // Digits: a NORAD id first (what operators type), else the satellite id.
  if (!s && allDigits(text) && text.size() <= 12) s = store.findByNorad(std::stoll(text));
  if (!s && allDigits(text) && text.size() <= 12) s = store.get(std::stoll(text));
  if (!s) {
    throw Error(ErrorCode::kNotFound,
                "no satellite named '" + text + "' (give its id, name or NORAD id; see GET /v1/satellites)",
                {.field = field, .got = text});
  }
  return *s;
}

storage::SatelliteRecord resolveSatellite(storage::Database& db, const nlohmann::json& value, const char* field) {
  if (value.is_number_integer()) {
    auto s = storage::SatelliteStore(db).get(value.get<std::int64_t>());
    if (!s) {
      throw Error(ErrorCode::kNotFound, "no satellite with this id (see GET /v1/satellites)",
                  {.field = field, .got = value.dump()});
    }
    return *s;
  }
  if (value.is_string()) return resolveSatelliteText(db, value.get<std::string>(), field);
  throw Error(ErrorCode::kInvalidArgument, std::string(field) + " must be a satellite id (integer), name or NORAD id",
              {.field = field, .expected = "integer or string", .got = value.type_name()});
}

std::vector<storage::TargetRecord> resolveTargets(storage::Database& db, const std::vector<std::string>& names,
                                                  const char* field) {
  storage::TargetStore store(db);
  std::vector<storage::TargetRecord> out;
  for (const std::string& n : names) {
    std::optional<storage::TargetRecord> t = store.findByName(n);
    if (!t && allDigits(n)) t = store.get(std::stoll(n));
    if (!t) {
      throw Error(ErrorCode::kNotFound, "no target '" + n + "' (give target ids or names; see GET /v1/targets)",
                  {.field = field, .got = n});
    }
    out.push_back(*t);
  }
  if (out.empty()) {
    throw Error(ErrorCode::kInvalidArgument, "no targets given (a comma-separated list of target names or ids)",
                {.field = field});
  }
  return out;
}

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> out;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    std::size_t end = text.find(',', pos);
    if (end == std::string::npos) end = text.size();
    std::string item = text.substr(pos, end - pos);
    const auto a = item.find_first_not_of(' '), b = item.find_last_not_of(' ');
    if (a != std::string::npos) out.push_back(item.substr(a, b - a + 1));
    pos = end + 1;
  }
  return out;
}

void checkWindow(const Instant& start, const Instant& end, double max_s, const char* field) {
  if (!(start < end)) {
    throw Error(ErrorCode::kInvalidArgument, std::string(field) + ": the start must be before the end",
                {.field = field, .expected = "start < end", .got = start.toIso8601(0) + " .. " + end.toIso8601(0)});
  }
  if ((end - start).toSeconds() > max_s) {
    throw Error(ErrorCode::kInvalidArgument,
                std::string(field) + " is too long: at most " + std::to_string(static_cast<long long>(max_s / 3600)) +
                    " h per request (split it)",
                {.field = field, .got = std::to_string((end - start).toSeconds() / 3600.0) + " h"});
  }
}

}  // namespace ogns::api
