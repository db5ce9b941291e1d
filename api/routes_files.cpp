// /v1/files: upload files for ingest and look at what was ingested.
//
//   POST /v1/files            raw body (any content type) or multipart/form-data
//                             with one file part; ?satellite=NAME (or a form
//                             field "satellite"), ?name=LABEL for raw bodies.
//                             201 ingested (Location: /v1/files/{id}); 200 with
//                             the earlier file when the same bytes were already
//                             ingested; 422 (parse / unknown satellite) or 501
//                             with the error and the id of the failure record.
//   GET  /v1/files            paged; ?status=ingested|failed
//   GET  /v1/files/{id}       status, error (file:line:column:field), counts
//
// The server spools upload bodies to files (RouteInfo::file_body), so the
// handler gets a path, never the bytes in memory. The ingest runs on its own
// SQLite connection when the database is a file: its transaction does not
// hold the service's connection, so other requests keep being answered
// (WAL readers are not blocked; other writers wait up to the busy timeout).

#include <filesystem>

#include "api/error_mapping.h"
#include "api/ingest_pipeline.h"
#include "api/ingest_pipeline_json.h"
#include "api/ingest_pipeline_multipart.h"
#include "api/json_io.h"
#include "api/service.h"
#include "core/error.h"
#include "storage/file_store.h"

namespace ogns::api {

namespace {

// The extracted file part of a multipart upload, removed after the request.
struct TempFile {
  std::string path;
  ~TempFile() {
    if (path.empty()) return;
    std::error_code ec;
    std::filesystem::remove(path, ec);
  }
};

Response failedResponse(const IngestResult& r) {
  const Error& e = *r.error;
  Response resp = errorResponse(e);
  Json body = Json::parse(resp.body);
  body["error"]["details"]["file_id"] = r.file.id;
  body["file"] = toJson(r.file);
  resp.body = body.dump(-1, ' ', false, Json::error_handler_t::replace);
  return resp;
}

IngestResult runIngest(ServiceContext& ctx, const std::string& path, const IngestOptions& o) {
  if (ctx.config.database_path.empty() || ctx.config.database_path == ":memory:") {
    return ctx.db->with([&](storage::Database& db) { return ingestFile(db, path, o); });
  }
  storage::OpenOptions open;
  open.create = false;
  open.migrate = false;  // the service migrated at start
  storage::Database db = storage::Database::open(ctx.config.database_path, open);
  return ingestFile(db, path, o);
}

// The original file name is a label shown to operators and written into
// provenance; it is never used as a path. A name with a directory part,
// control characters or "."/".." is refused all the same: a client that
// sends "../../etc/passwd" is broken or hostile, and the label would
// mislead whoever reads the file list later.
void checkFileLabel(const std::string& name, const char* field) {
  const auto refuse = [&](const std::string& why) {
    throw Error(ErrorCode::kInvalidArgument, "file name " + why + ": send the base name only (e.g. graa0800.07o.gz)",
                {.field = field, .expected = "a base file name, 1..255 bytes", .got = name.substr(0, 80)});
  };
  if (name.empty() || name.size() > 255) refuse("must be 1..255 bytes");
  if (name == "." || name == "..") refuse("must not be '.' or '..'");
  for (unsigned char c : name) {
    if (c < 0x20 || c == 0x7f) refuse("must not contain control characters");
    if (c == '/' || c == '\\') refuse("must not contain a directory part ('/' or '\\')");
  }
}

}  // namespace

void addFileRoutes(Router& r, ServiceContext& ctx) {
  RouteInfo upload{"POST", "/v1/files", "Upload a file for ingest (operator): raw body or multipart/form-data"};
  upload.min_role = storage::Role::kOperator;
  upload.mutating = true;
  upload.tag = "files";
  upload.body_limit = 512ull << 20;
  upload.file_body = true;
  upload.success_status = 201;
  upload.query = {{"satellite", "satellite (name or NORAD id) the observations belong to; default: the file's marker name"},
                  {"name", "label for a raw-body upload (default 'upload'); stored as given, never used as a path"}};
  r.add(upload, [&ctx](const Request& req, const PathParams&) {
    if (req.body_file.empty()) {
      throw Error(ErrorCode::kInternal, "the upload body was not spooled to a file (route needs file_body)");
    }
    std::error_code ec;
    const auto size = std::filesystem::file_size(req.body_file, ec);
    if (ec || size == 0) {
      throw Error(ErrorCode::kInvalidArgument, "empty upload: send the file as the body (curl --data-binary @FILE) "
                                               "or as a form part (curl -F file=@FILE)", {.field = "body"});
    }
    IngestOptions o;
    o.received_by = req.principal ? req.principal->name : "api";
    if (const std::string* s = req.param("satellite")) o.satellite = *s;
    std::string path = req.body_file;
    std::string name = req.param("name") ? *req.param("name") : std::string("upload");
    bool mp_used = false;
    TempFile part;
    const std::string* ct = req.header("content-type");
    if (const auto boundary = multipartBoundary(ct ? *ct : std::string())) {
      part.path = req.body_file + ".file";
      const MultipartUpload mp = extractMultipartFile(req.body_file, *boundary, part.path);
      path = part.path;
      mp_used = true;
      if (!mp.filename.empty()) name = mp.filename;
      if (auto it = mp.fields.find("satellite"); it != mp.fields.end() && !o.satellite) o.satellite = it->second;
      if (auto it = mp.fields.find("name"); it != mp.fields.end() && mp.filename.empty()) name = it->second;
    }
    checkFileLabel(name, mp_used ? "filename" : "name");
    o.original_name = name;
    const IngestResult res = runIngest(ctx, path, o);
    switch (res.outcome) {
      case IngestOutcome::kIngested: {
        Response resp = jsonResponse(toJson(res), 201);
        resp.headers.emplace_back("Location", "/v1/files/" + std::to_string(res.file.id));
        return resp;
      }
      case IngestOutcome::kAlreadyIngested: return jsonResponse(toJson(res), 200);
      case IngestOutcome::kFailed: return failedResponse(res);
    }
    throw Error(ErrorCode::kInternal, "unknown ingest outcome");
  });

  RouteInfo list{"GET", "/v1/files", "List ingested files and failed attempts"};
  list.tag = "files";
  list.query = {{"after", "page cursor (the previous page's 'next')", "integer"},
                {"limit", "1..1000", "integer"},
                {"status", "ingested | failed"}};
  r.add(list, [&ctx](const Request& req, const PathParams&) {
    const PageParams pp = pageParams(req);
    std::optional<storage::FileStatus> status;
    if (const std::string* s = req.param("status")) {
      if (*s == "ingested") status = storage::FileStatus::kIngested;
      else if (*s == "failed") status = storage::FileStatus::kFailed;
      else throw Error(ErrorCode::kInvalidArgument, "unknown status", {.field = "status", .expected = "ingested | failed", .got = *s});
    }
    auto p = ctx.db->read([&](storage::Database& db) { return storage::FileStore(db).list({pp.after_id, pp.limit}, status); });
    Json items = Json::array();
    for (const auto& f : p.items) items.push_back(toJson(f));
    return pageResponse(std::move(items), p.next_after_id);
  });

  RouteInfo show{"GET", "/v1/files/{id}", "Show a file: status, error (file:line:column:field), counts"};
  show.tag = "files";
  r.add(show, [&ctx](const Request&, const PathParams& pp) {
    const std::int64_t id = pathId(pp.at("id"), "id");
    auto f = ctx.db->read([&](storage::Database& db) { return storage::FileStore(db).get(id); });
    if (!f) throw Error(ErrorCode::kNotFound, "no file with this id", {.field = "id", .got = pp.at("id")});
    return jsonResponse(toJson(*f));
  });
}

}  // namespace ogns::api
