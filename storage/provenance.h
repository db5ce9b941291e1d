#pragma once
// Provenance queries: which files are behind a run, and which runs and files
// are behind a schedule. The chain of a schedule is its run (the flyby
// prediction it serves) and that run's ancestors through parent_run_id
// (e.g. the RDEKF run whose orbit was propagated), each with its exact input
// files (name, SHA-256, format) — enough to say, for an uploaded command
// list, which bytes produced it.

#include <cstdint>
#include <string>
#include <vector>

#include "storage/database.h"
#include "storage/od_run_store.h"
#include "storage/schedule_store.h"
#include "storage/sha256.h"

namespace ogns::storage {

struct TracedInput {
  std::int64_t file_id = 0;
  std::string role;
  std::string original_name;
  Sha256Digest sha256{};
  std::string format;
};

struct TracedRun {
  OdRunRecord run;
  int depth = 0;  // 0 = the schedule's own run, 1 = its parent, ...
  std::vector<TracedInput> inputs;
};

struct ScheduleTrace {
  ScheduleRecord schedule;
  std::vector<TracedRun> runs;          // depth order
  std::vector<TracedInput> all_inputs;  // every distinct file of the chain, by file id
};

std::vector<TracedInput> runInputs(Database& db, std::int64_t run_id);
// The run and its ancestors. Throws Error(kNotFound).
std::vector<TracedRun> traceRun(Database& db, std::int64_t run_id);
// Throws Error(kNotFound) for an unknown schedule.
ScheduleTrace traceSchedule(Database& db, std::int64_t schedule_id);

}  // namespace ogns::storage
