#pragma once
// Claiming jobs from a separate worker process (`ogns worker`, issue 18):
// the job kinds a worker can run, and the wake-up channel. The claim is
// JobStore::claimNext's (PostgreSQL: FOR UPDATE SKIP LOCKED plus the job's
// lease, storage/job_store.cpp) restricted to those kinds, so a worker never
// takes a job it cannot run (a 'source_fetch' job needs the daemon's
// configuration).

#include <optional>
#include <string>
#include <vector>

#include "storage/database.h"
#include "storage/job_store.h"

namespace ogns::storage {

// The LISTEN/NOTIFY channel JobStore::enqueue notifies on PostgreSQL.
inline constexpr const char* kJobsChannel = "ogns_jobs";

// The oldest queued job whose kind is one of `kinds`, claimed (running,
// attempts + 1) with its lease; nullopt when there is none.
std::optional<JobRecord> claimNextOfKinds(Database& db, const std::vector<std::string>& kinds);

}  // namespace ogns::storage
