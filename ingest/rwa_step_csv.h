#pragma once
// Reaction-wheel step-input records (seed 000 Sec. 5.2), one CSV per step
// test, read for `ogns rwa-fit` and the rwa_fit job (api/adcs_jobs.h).
//
// CSV: a header naming the columns, then one sample per line; lines starting
// with '#' and blank lines are skipped. The column names carry the unit:
// time_s; current_A or current_mA; speed_radps or speed_rpm. Other columns are
// ignored. The sample time must be uniform (within 1 %) inside a record.
// Errors: Error(kParse) naming the file (the given name), line and column.

#include <istream>
#include <string>

#include "core/adcs/reaction_wheel.h"

namespace ogns::ingest {

struct RwaStepRecord {
  std::string file;          // the name given (path, or "records[0]" for a request body)
  adcs::WheelRecord rec;     // current [A], speed [rad/s]
  double sample_time_s = 0;  // uniform sample time [s]
};

RwaStepRecord readRwaStepCsv(std::istream& in, const std::string& name);
// Opens `path` (Error(kIo) when it cannot) and reads it.
RwaStepRecord readRwaStepCsvFile(const std::string& path);

}  // namespace ogns::ingest
