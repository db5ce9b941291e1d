#pragma once
// The JSON of an imaging plan (issue 16), one function for both faces: the
// API's schedule view (POST/GET /v1/schedules, `imaging.plan`) and
// `ogns plan --json` with imaging options, so that both print the same plan
// for the same inputs. Optional: the fly-through summary per imageable flyby
// (core/imaging/plan_flythrough.h) as `flythrough` on each flyby.

#include <nlohmann/json.hpp>

#include <cstdint>
#include <span>

#include "core/flyby/target.h"
#include "core/imaging/imaging_planner.h"
#include "core/imaging/plan_flythrough.h"

namespace ogns::api {

nlohmann::json imagingSlewJson(const imaging::SlewRecord& s, const imaging::ImagingPlan& plan, std::span<const Target> targets);

// target_ids: the storage ids of the targets (or empty: no "target_id").
// flythrough: when given, each imageable flyby gets its flight summary and
// the plan a "flythrough" block with the controller and the worst figures.
nlohmann::json imagingPlanJson(const imaging::ImagingPlan& plan, std::span<const Target> targets,
                               std::span<const std::int64_t> target_ids,
                               const imaging::FlythroughResult* flythrough = nullptr,
                               const imaging::FlythroughConfig* flythrough_config = nullptr);

}  // namespace ogns::api
