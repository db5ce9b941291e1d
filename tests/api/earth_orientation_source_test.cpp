// Earth orientation through the ingest pipeline (api/earth_orientation_source.h,
// storage/eop_store.h): an IERS file is stored once (SHA-256), the newest
// stored series is what conversions use, and every use says whether its time
// was inside the table.

#include "tests/support/test_database.h"
#include "api/earth_orientation_source.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "api/ingest_pipeline.h"
#include "core/error.h"
#include "storage/eop_store.h"
#include "tests/support/test_data.h"

namespace ogns::api {
namespace {

namespace fs = std::filesystem;

const char* kRows =
    "20 1 1 58849.00 I  0.076577 0.000032  0.282336 0.000027  I-0.1771554 0.0000055  0.4379 0.0061  I  -108.252    1.014    -6.403    0.117\n"
    "20 1 2 58850.00 I  0.074813 0.000032  0.282929 0.000031  I-0.1776234 0.0000063  0.4895 0.0045  I  -108.302    1.014    -6.406    0.117\n"
    "20 1 3 58851.00 P  0.073000 0.000500  0.283500 0.000400  P-0.1781000 0.0001000                 P  -108.300    1.000    -6.400    0.100\n";

class EopPipeline : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("ogns_eop_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  storage::Database db_ = ogns::test::openTestDatabase();
  fs::path dir_;
};

TEST_F(EopPipeline, StoredOnceAndUsedWithAReport) {
  // Nothing stored: zeros, and the report says so.
  const EopUse none = EopSource::newestStored(db_).at(Instant::fromUtc(2020, 1, 1));
  EXPECT_FALSE(none.in_table);
  EXPECT_EQ(none.source, "none");
  EXPECT_NE(none.warning.find("no Earth orientation table"), std::string::npos) << none.warning;
  EXPECT_EQ(none.eop.ut1_minus_utc, 0.0);

  const std::string path = write("finals.small", kRows);
  const IngestResult a = ingestFile(db_, path, {.original_name = "finals.small"});
  ASSERT_EQ(a.outcome, IngestOutcome::kIngested) << (a.error ? a.error->what() : "");
  EXPECT_EQ(a.file.format, "iers_finals");
  EXPECT_EQ(a.file.record_count, 3);
  const IngestResult again = ingestFile(db_, path, {.original_name = "copy"});
  EXPECT_EQ(again.outcome, IngestOutcome::kAlreadyIngested);
  EXPECT_EQ(again.file.id, a.file.id);

  const EopSource src = EopSource::newestStored(db_);
  EXPECT_EQ(src.fileId(), a.file.id);
  const EopUse in = src.at(Instant::fromUtc(2020, 1, 1));
  EXPECT_TRUE(in.in_table);
  EXPECT_FALSE(in.predicted);
  EXPECT_TRUE(in.warning.empty()) << in.warning;
  // 1e-12 s: the table holds 7 decimals; UT1-UTC is interpolated as UT1-TAI (1e-15 s round-off).
  EXPECT_NEAR(in.eop.ut1_minus_utc, -0.1771554, 1e-12);
  EXPECT_NE(in.source.find("finals.small"), std::string::npos) << in.source;
  const EopUse pred = src.at(Instant::fromUtc(2020, 1, 2, 18));
  EXPECT_TRUE(pred.in_table);
  EXPECT_TRUE(pred.predicted);
  EXPECT_NE(pred.warning.find("predicted"), std::string::npos) << pred.warning;
  const EopUse out = src.at(Instant::fromUtc(2021, 6, 1));
  EXPECT_FALSE(out.in_table);
  EXPECT_EQ(out.eop.ut1_minus_utc, 0.0);
  EXPECT_NE(out.warning.find("outside the Earth orientation table (2020-01-01 .. 2020-01-03)"), std::string::npos)
      << out.warning;
  const nlohmann::json j = out.toJson();
  EXPECT_EQ(j["in_table"], false);
  EXPECT_TRUE(j.contains("warning"));

  // A newer series replaces it for every conversion.
  const std::string newer = write("finals.newer", std::string(kRows) +
      "20 1 4 58852.00 I  0.071000 0.000032  0.284000 0.000027  I-0.1790000 0.0000055  0.4000 0.0061  I  -108.252    1.014    -6.403    0.117\n");
  const IngestResult b = ingestFile(db_, newer, {.original_name = "finals.newer"});
  ASSERT_EQ(b.outcome, IngestOutcome::kIngested);
  EXPECT_EQ(EopSource::newestStored(db_).fileId(), b.file.id);
  EXPECT_TRUE(EopSource::newestStored(db_).at(Instant::fromUtc(2020, 1, 3, 12)).in_table);
}

TEST_F(EopPipeline, AMalformedSeriesLeavesOnlyItsErrorRecord) {
  std::string bad = kRows;
  bad.replace(bad.find("-0.1776234"), 10, "-0.17x6234");
  const IngestResult r = ingestFile(db_, write("finals.bad", bad), {.original_name = "finals.bad"});
  ASSERT_EQ(r.outcome, IngestOutcome::kFailed);
  ASSERT_TRUE(r.error);
  EXPECT_EQ(r.error->context().line, 2);
  EXPECT_EQ(r.error->context().column, 59);
  EXPECT_EQ(r.error->context().field, "UT1-UTC");
  EXPECT_TRUE(EopSource::newestStored(db_).empty());
}

TEST_F(EopPipeline, FromFileForTheCli) {
  const EopSource s = EopSource::fromFile(write("finals.cli", kRows));
  EXPECT_EQ(s.source(), "--eop finals.cli (finals)");
  EXPECT_NEAR(s.at(Instant::fromUtc(2020, 1, 2)).eop.ut1_minus_utc, -0.1776234, 1e-12);  // as above
  EXPECT_TRUE(EopSource::fromOptionalFile("").empty());
  EXPECT_THROW(EopSource::fromFile(write("not.eop", "hello\n")), Error);
}

// Reference: the real finals.all (../shared/data/iers), ingested; its
// 2023-03-23 row (UT1-UTC -0.0238902 s, columns 59-68) comes back from the
// store exactly (tolerance 1e-12 s: REAL storage of the parsed double).
class EopPipelineRef : public EopPipeline {};

TEST_F(EopPipelineRef, RealFinalsAll) {
  OGNS_REQUIRE_SHARED("iers/finals.all");
  const IngestResult r = ingestFile(db_, test::sharedData("iers/finals.all"));
  ASSERT_EQ(r.outcome, IngestOutcome::kIngested) << (r.error ? r.error->what() : "");
  EXPECT_EQ(r.file.record_count, 19717);
  const EopUse u = EopSource::newestStored(db_).at(Instant::fromUtc(2023, 3, 23));
  EXPECT_TRUE(u.in_table);
  EXPECT_NEAR(u.eop.ut1_minus_utc, -0.0238902, 1e-12);
}

}  // namespace
}  // namespace ogns::api
