// ADCS simulation runs and reaction-wheel fits (issue 15) as jobs; their
// result (the CLI's summary JSON) is stored with the job: GET /v1/jobs/{id}.
//
//   POST /v1/adcs-sim-runs   body = the `ogns adcs-sim` scenario JSON (schema in
//                            api/adcs_jobs.h; a bad field -> 400 naming it) -> 202 {"job"}
//   GET  /v1/adcs-sim-runs/{id}/timeseries?every=N&format=csv|json
//                            the time series of adcs_sim job {id} (stored as a product file by the
//                            job, api/adcs_jobs.h), every N-th stored row (default 1); 409 until the
//                            job succeeded, 404 for another job kind or a run that stored none
//   POST /v1/rwa-fits        {files: [file ids of ingested rwa_step_csv uploads] | records: [{name, csv}],
//                             inertia_kgm2, fit_inertia, viscous_only, w_delta_radps, each} -> 202 {"job"};
//                            the result lists each input's name, file id (when uploaded) and SHA-256.

#include <cstdlib>
#include <string_view>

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

  RouteInfo series{"GET", "/v1/adcs-sim-runs/{id}/timeseries",
                   "Time series of an ADCS simulation job (id = the job's id): CSV or JSON, decimated by `every`"};
  series.tag = "adcs";
  series.query = {{"every", "keep every N-th stored row (integer >= 1, default 1)", "integer"},
                  {"format", "csv (default) | json (columns + rows of numbers)"}};
  series.response_content_type = "text/csv";
  r.add(series, [&ctx](const Request& req, const PathParams& pp) {
    const std::string format = req.param("format") ? *req.param("format") : "csv";
    if (format != "csv" && format != "json")
      throw Error(ErrorCode::kInvalidArgument, "unknown format", {.field = "format", .expected = "csv | json", .got = format});
    long long every = 1;
    if (const std::string* e = req.param("every")) {
      char* end = nullptr;
      every = std::strtoll(e->c_str(), &end, 10);
      if (e->empty() || *end != '\0' || every < 1 || every > 100000000)
        throw Error(ErrorCode::kInvalidArgument, "every must be an integer >= 1", {.field = "every", .expected = "an integer in [1, 1e8]", .got = *e});
    }
    const std::string& id_text = pp.at("id");
    char* end = nullptr;
    const long long id = std::strtoll(id_text.c_str(), &end, 10);
    if (id_text.empty() || *end != '\0' || id < 1)
      throw Error(ErrorCode::kInvalidArgument, "not a job id", {.field = "id", .expected = "a positive integer", .got = id_text});
    return ctx.db->with([&](storage::Database& db) {
      const auto job = storage::JobStore(db).get(id);
      if (!job || job->kind != "adcs_sim")
        throw Error(ErrorCode::kNotFound, "no ADCS simulation job with this id", {.field = "id", .got = id_text});
      if (job->status != storage::JobStatus::kSucceeded)
        throw Error(ErrorCode::kConflict, std::string("the job is ") + storage::jobStatusName(job->status) +
                                              "; its time series exists once it succeeded",
                    {.field = "id", .expected = "a succeeded job", .got = storage::jobStatusName(job->status)});
      const Json result = Json::parse(job->result.value_or("{}"));
      if (!result.contains("timeseries"))
        throw Error(ErrorCode::kNotFound, "this run stored no time series (it ran before they were stored)", {.field = "id", .got = id_text});
      const Json& ts = result.at("timeseries");
      const std::int64_t file_id = ts.at("file_id").get<std::int64_t>();
      const std::string text = archiveText(db, file_id, "adcs-sim-series.csv");
      // Header, then every N-th data row.
      std::string out;
      Json rows = Json::array();
      std::size_t pos = 0, row = 0;
      bool header = true;
      while (pos < text.size()) {
        std::size_t nl = text.find('\n', pos);
        if (nl == std::string::npos) nl = text.size();
        const std::string_view line(text.data() + pos, nl - pos);
        if (header || row++ % static_cast<std::size_t>(every) == 0) {
          if (format == "csv") {
            out.append(line);
            out += '\n';
          } else if (!header) {
            Json v = Json::array();
            std::size_t a = 0;
            while (a <= line.size()) {
              std::size_t b = line.find(',', a);
              if (b == std::string_view::npos) b = line.size();
              v.push_back(std::strtod(std::string(line.substr(a, b - a)).c_str(), nullptr));
              a = b + 1;
            }
            rows.push_back(std::move(v));
          }
        }
        header = false;
        pos = nl + 1;
      }
      if (format == "json") {
        return jsonResponse(Json{{"job_id", id},
                                 {"file_id", file_id},
                                 {"every", every},
                                 {"step_s", ts.at("step_s").get<double>() * static_cast<double>(every)},
                                 {"columns", ts.at("columns")},
                                 {"count", rows.size()},
                                 {"rows", rows}});
      }
      Response resp;
      resp.content_type = "text/csv";
      resp.body = std::move(out);
      return resp;
    });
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
