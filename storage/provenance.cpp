#include "storage/provenance.h"

#include <cstring>
#include <map>

#include "core/error.h"
#include "storage/queries.h"

namespace ogns::storage {

std::vector<TracedInput> runInputs(Database& db, std::int64_t run_id) {
  Statement q = db.prepare(queries::kInputsOfRun);
  q.bind(1, run_id);
  std::vector<TracedInput> out;
  while (q.step()) {
    TracedInput in;
    in.file_id = q.int64(0);
    in.role = q.text(1);
    in.original_name = q.text(2);
    const auto b = q.blob(3);
    if (b.size() == in.sha256.size()) std::memcpy(in.sha256.data(), b.data(), b.size());
    in.format = q.optText(4).value_or("");
    out.push_back(in);
  }
  return out;
}

namespace {
std::vector<TracedRun> chainFrom(Database& db, std::int64_t run_id) {
  OdRunStore runs(db);
  std::vector<TracedRun> out;
  std::optional<std::int64_t> next = run_id;
  int depth = 0;
  // parent_run_id < id (CHECK in the schema), so the chain ends.
  while (next) {
    auto r = runs.get(*next);
    if (!r) throw Error(ErrorCode::kNotFound, "no run with this id", {.field = "run_id", .got = std::to_string(*next)});
    TracedRun t{*r, depth++, runInputs(db, r->id)};
    next = r->parent_run_id;
    out.push_back(std::move(t));
  }
  return out;
}
}  // namespace

std::vector<TracedRun> traceRun(Database& db, std::int64_t run_id) { return chainFrom(db, run_id); }

ScheduleTrace traceSchedule(Database& db, std::int64_t schedule_id) {
  ScheduleTrace t;
  auto s = ScheduleStore(db).get(schedule_id);
  if (!s) throw Error(ErrorCode::kNotFound, "no schedule with this id", {.field = "id", .got = std::to_string(schedule_id)});
  t.schedule = *s;
  // The recursive query is the one the API documents; the per-run reads use the same chain.
  Statement q = db.prepare(queries::kRunChainOfSchedule);
  q.bind(1, schedule_id);
  OdRunStore runs(db);
  std::map<std::int64_t, TracedInput> files;
  while (q.step()) {
    auto r = runs.get(q.int64(0));
    if (!r) throw Error(ErrorCode::kDatabase, "schedule " + std::to_string(schedule_id) + " refers to a missing run");
    TracedRun tr{*r, static_cast<int>(q.int64(1)), runInputs(db, r->id)};
    for (const auto& in : tr.inputs) files.emplace(in.file_id, in);
    t.runs.push_back(std::move(tr));
  }
  for (auto& [id, in] : files) t.all_inputs.push_back(in);
  return t;
}

}  // namespace ogns::storage
