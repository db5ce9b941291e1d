// ADCS simulation runs and reaction-wheel fits (issue 15) as jobs; their
// result (the CLI's summary JSON) is stored with the job: GET /v1/jobs/{id}.
//
//   POST /v1/adcs-sim-runs   body = the `ogns adcs-sim` scenario JSON (schema in
//                            api/adcs_jobs.h; a bad field -> 400 naming it) -> 202 {"job"}
//   POST /v1/rwa-fits        {files: [file ids of ingested rwa_step_csv uploads] | records: [{name, csv}],
//                             inertia_kgm2, fit_inertia, viscous_only, w_delta_radps, each} -> 202 {"job"};
//                            the result lists each input's name, file id (when uploaded) and SHA-256.

#include "api/adcs_jobs.h"
#include "api/codecs.h"
#include "api/json_io.h"
#include "api/service.h"
#include "core/error.h"
#include "ingest/common/line_source.h"
#include "storage/file_store.h"
#include "storage/job_store.h"
#include "storage/sha256.h"

namespace ogns::api {

namespace {

constexpr const char* kRwaFormat = "rwa_step_csv";
constexpr std::size_t kMaxRecords = 100;

const Json kRwaFitSchema = {
    {"type", "object"},
    {"additionalProperties", false},
    {"properties",
     {{"files", {{"type", "array"}, {"items", {{"type", "integer"}}}, {"description", "ids of ingested rwa_step_csv files (POST /v1/files), in trend order"}}},
      {"records", {{"type", "array"}, {"description", "inline step records, in trend order"},
                   {"items", {{"type", "object"}, {"required", Json::array({"csv"})},
                              {"properties", {{"name", {{"type", "string"}}}, {"csv", {{"type", "string"}, {"description", "header time_s, current_A|current_mA, speed_radps|speed_rpm"}}}}}}}}},
      {"inertia_kgm2", {{"type", "number"}, {"description", "wheel inertia J [kg m^2], fixed unless fit_inertia (default 8.238e-6)"}}},
      {"fit_inertia", {{"type", "boolean"}}},
      {"viscous_only", {{"type", "boolean"}, {"description", "seed 000 Eq. 5.5 (c = 0)"}}},
      {"w_delta_radps", {{"type", "number"}, {"description", "w_delta of Eq. 5.14 [rad/s] (default 8)"}}},
      {"each", {{"type", "boolean"}, {"description", "fit each record alone and report the friction trend (default: true with >= 2 records)"}}}}}};

// The uploaded text again from the (gzip) archive, one '\n' per line.
std::string archiveText(storage::Database& db, std::int64_t file_id, const std::string& name) {
  std::string bytes;
  storage::FileStore(db).readArchive(file_id, [&](const unsigned char* p, std::size_t n) {
    bytes.append(reinterpret_cast<const char*>(p), n);
  });
  auto src = ingest::TextLineSource::fromMemory(name, bytes);
  std::string text;
  std::string_view l;
  while (src->next(l)) {
    text.append(l);
    text += '\n';
  }
  return text;
}

double optNumber(const Json& b, const char* f, double def, double lo, double hi) {
  if (!b.contains(f)) return def;
  const Json& v = b.at(f);
  if (!v.is_number() || !(v.get<double>() > lo) || v.get<double>() > hi)
    throw Error(ErrorCode::kInvalidArgument, std::string(f) + " out of range",
                {.field = f, .expected = "a number in (" + std::to_string(lo) + ", " + std::to_string(hi) + "]", .got = v.dump()});
  return v.get<double>();
}

bool optBool(const Json& b, const char* f, bool def) {
  if (!b.contains(f)) return def;
  if (!b.at(f).is_boolean()) throw Error(ErrorCode::kInvalidArgument, std::string(f) + " must be a boolean", {.field = f, .expected = "true or false", .got = b.at(f).dump()});
  return b.at(f).get<bool>();
}

// Validates the request fully (every record parsed, so a bad CSV is a 400
// now, not a failed job) and returns the job parameters.
Json rwaFitJobParams(storage::Database& db, const Json& body) {
  rejectUnknownFields(body, {"files", "records", "inertia_kgm2", "fit_inertia", "viscous_only", "w_delta_radps", "each"});
  Json recs = Json::array();
  if (body.contains("files")) {
    const Json& f = body.at("files");
    if (!f.is_array()) throw Error(ErrorCode::kInvalidArgument, "files must be an array of file ids", {.field = "files", .got = f.dump().substr(0, 40)});
    for (std::size_t k = 0; k < f.size(); ++k) {
      const std::string field = "files[" + std::to_string(k) + "]";
      if (!f[k].is_number_integer()) throw Error(ErrorCode::kInvalidArgument, "not a file id", {.field = field, .expected = "an integer", .got = f[k].dump()});
      const std::int64_t id = f[k].get<std::int64_t>();
      auto rec = storage::FileStore(db).get(id);
      if (!rec) throw Error(ErrorCode::kNotFound, "no file with this id", {.field = field, .got = std::to_string(id)});
      if (rec->status != storage::FileStatus::kIngested || rec->format.value_or("") != kRwaFormat)
        throw Error(ErrorCode::kUnprocessable, "file " + std::to_string(id) + " is not an ingested " + kRwaFormat + " file",
                    {.field = field, .expected = kRwaFormat, .got = rec->format.value_or("(failed file)")});
      recs.push_back({{"name", rec->original_name}, {"file_id", id}, {"sha256", storage::toHex(rec->sha256)}, {"csv", archiveText(db, id, rec->original_name)}});
    }
  }
  if (body.contains("records")) {
    const Json& r = body.at("records");
    if (!r.is_array()) throw Error(ErrorCode::kInvalidArgument, "records must be an array", {.field = "records", .got = r.dump().substr(0, 40)});
    for (std::size_t k = 0; k < r.size(); ++k) {
      const std::string field = "records[" + std::to_string(k) + "]";
      if (!r[k].is_object() || !r[k].contains("csv") || !r[k].at("csv").is_string())
        throw Error(ErrorCode::kInvalidArgument, "a record is {name, csv}", {.field = field + ".csv", .expected = "a CSV text"});
      std::string name = field;
      if (r[k].contains("name")) {
        if (!r[k].at("name").is_string()) throw Error(ErrorCode::kInvalidArgument, "name must be a string", {.field = field + ".name"});
        name = r[k].at("name").get<std::string>();
      }
      const std::string csv = r[k].at("csv").get<std::string>();
      recs.push_back({{"name", name}, {"sha256", storage::toHex(storage::sha256Of(csv))}, {"csv", csv}});
    }
  }
  if (recs.empty()) throw Error(ErrorCode::kInvalidArgument, "give files or records", {.field = "files", .expected = "at least one record"});
  if (recs.size() > kMaxRecords)
    throw Error(ErrorCode::kInvalidArgument, "too many records", {.field = "records", .expected = "<= " + std::to_string(kMaxRecords)});
  // Parse now: a bad record is a 400 naming the record, line and column.
  double ts0 = 0.0;
  for (const auto& rec : recs) {
    std::istringstream in(rec.at("csv").get<std::string>());
    const ingest::RwaStepRecord r = ingest::readRwaStepCsv(in, rec.at("name").get<std::string>());
    if (ts0 == 0.0) ts0 = r.sample_time_s;
    if (std::abs(r.sample_time_s - ts0) > 0.01 * ts0)
      throw Error(ErrorCode::kInvalidArgument, "rwa-fit: records have different sample times",
                  {.file = r.file, .field = "time_s", .expected = std::to_string(ts0) + " s", .got = std::to_string(r.sample_time_s)});
  }
  Json o{{"inertia_kgm2", optNumber(body, "inertia_kgm2", 8.238e-6, 0.0, 1.0)},
         {"fit_inertia", optBool(body, "fit_inertia", false)},
         {"viscous_only", optBool(body, "viscous_only", false)},
         {"w_delta_radps", optNumber(body, "w_delta_radps", 8.0, 0.0, 1e4)},
         {"each", optBool(body, "each", recs.size() >= 2)}};
  return Json{{"records", recs}, {"options", o}};
}

Response queued(const storage::JobRecord& job, const std::string& what) {
  Response resp = jsonResponse(Json{{"job", toJson(job)},
                                    {"links", {{"job", "/v1/jobs/" + std::to_string(job.id)}}},
                                    {"message", "queued: the job's result is the " + what + " (GET /v1/jobs/" + std::to_string(job.id) + ")"}},
                               202);
  resp.headers.emplace_back("Location", "/v1/jobs/" + std::to_string(job.id));
  return resp;
}

}  // namespace

void addAdcsRoutes(Router& r, ServiceContext& ctx) {
  RouteInfo sim{"POST", "/v1/adcs-sim-runs", "Start a closed-loop magnetorquer ADCS simulation (operator) from an `ogns adcs-sim` scenario, as a job"};
  sim.min_role = storage::Role::kOperator;
  sim.mutating = true;
  sim.tag = "adcs";
  sim.request_schema = {{"type", "object"},
                        {"required", Json::array({"duration_orbits", "control_period_s", "spacecraft", "controller"})},
                        {"description", "the `ogns adcs-sim` scenario (see `ogns adcs-sim --help`); unknown, missing or out-of-range fields -> 400 naming the field"}};
  sim.success_status = 202;
  r.add(sim, [&ctx](const Request& req, const PathParams&) {
    const Json body = parseJsonObject(req);
    (void)parseAdcsScenario(body, "request body");  // 400 naming the field
    const std::string who = req.principal ? req.principal->name : "api";
    auto job = ctx.db->with([&](storage::Database& db) {
      return storage::JobStore(db).enqueue("adcs_sim", Json{{"scenario", body}}.dump(), who);
    });
    return queued(job, "simulation summary");
  });

  RouteInfo fit{"POST", "/v1/rwa-fits", "Identify a reaction wheel's motor model (J, K_tau, b, c) from step records (operator), as a job"};
  fit.min_role = storage::Role::kOperator;
  fit.mutating = true;
  fit.tag = "adcs";
  fit.request_schema = kRwaFitSchema;
  fit.success_status = 202;
  r.add(fit, [&ctx](const Request& req, const PathParams&) {
    const Json body = parseJsonObject(req);
    const std::string who = req.principal ? req.principal->name : "api";
    auto job = ctx.db->with([&](storage::Database& db) {
      return storage::JobStore(db).enqueue("rwa_fit", rwaFitJobParams(db, body).dump(), who);
    });
    return queued(job, "fit report");
  });
}

}  // namespace ogns::api
