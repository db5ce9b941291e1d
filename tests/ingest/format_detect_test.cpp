// Format detection from content: every shared data file, our test files,
// and small samples of the formats read elsewhere (OMM, TLE). The names of
// the samples are deliberately misleading: only the content counts.

#include "ingest/format_detect.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "tests/support/test_data.h"

namespace ogns::ingest {
namespace {

DetectedFormat mem(const std::string& text) { return detectFormatFromMemory("sample.dat", text); }

TEST(FormatDetect, RinexVersionRecords) {
  DetectedFormat d = mem("     3.04           N: GNSS NAV DATA    M: MIXED            RINEX VERSION / TYPE\n");
  EXPECT_EQ(d.format, FileFormat::kRinexNav);
  EXPECT_EQ(d.version, "3.04");
  EXPECT_EQ(d.constellation, "mixed");
  d = mem("     4.00           N: GNSS NAV DATA    E: GALILEO          RINEX VERSION / TYPE\n");
  EXPECT_EQ(d.constellation, "Galileo");
  d = mem("     2.01           GLONASS NAV DATA                        RINEX VERSION / TYPE\n");
  EXPECT_EQ(d.format, FileFormat::kRinexNav);
  EXPECT_EQ(d.constellation, "GLONASS");
  d = mem("     2.10           N: GPS NAV DATA                         RINEX VERSION / TYPE\n");
  EXPECT_EQ(d.constellation, "GPS");
  d = mem("     3.04           C                   M                   RINEX VERSION / TYPE\n");
  EXPECT_EQ(d.format, FileFormat::kRinexClock);
  d = mem("     4.01           OBSERVATION DATA    M                   RINEX VERSION / TYPE\n");
  EXPECT_EQ(d.format, FileFormat::kRinexObs);
  EXPECT_EQ(d.version, "4.01");
  d = mem("3.0                 COMPACT RINEX FORMAT                    CRINEX VERS   / TYPE\n"
          "RNX2CRX ver.4.0.7                       28-Dec-21 00:13     CRINEX PROG / DATE\n"
          "     3.04           OBSERVATION DATA    M                   RINEX VERSION / TYPE\n");
  EXPECT_EQ(d.format, FileFormat::kCrinex);
  EXPECT_EQ(d.version, "3.0");
  EXPECT_EQ(d.wrapped, "3.04");
  EXPECT_NE(d.reason.find("CRINEX VERS"), std::string::npos);
}

TEST(FormatDetect, OrbitAndElementFormats) {
  EXPECT_EQ(mem("#dP2020  5  1  0  0  0.00000000      96 ORBIT IGS14 HLM  IGS\n").format, FileFormat::kSp3);
  EXPECT_EQ(mem("#dP2020  5  1  0  0  0.00000000      96 ORBIT IGS14 HLM  IGS\n").version, "d");
  const std::string l1 = "1 25544U 98067A   20336.52609954  .00001264  00000-0  30856-4 0  9993";
  const std::string l2 = "2 25544  51.6455 209.7417 0001929 129.9626 343.5813 15.49098542258180";
  EXPECT_EQ(mem(l1 + "\n" + l2 + "\n").version, "2-line");
  EXPECT_EQ(mem("ISS (ZARYA)\n" + l1 + "\n" + l2 + "\n").version, "3-line");
  EXPECT_EQ(mem("# comment\n#\nISS (ZARYA)\n" + l1 + "\n" + l2 + "\n").format, FileFormat::kTle);
  EXPECT_EQ(mem("CCSDS_OMM_VERS = 2.0\nCREATION_DATE = 2020-12-01\nOBJECT_NAME = ISS\n").format, FileFormat::kOmmKvn);
  EXPECT_EQ(mem("<?xml version=\"1.0\"?>\n<ndm><omm id=\"CCSDS_OMM_VERS\" version=\"2.0\">\n").format, FileFormat::kOmmXml);
  EXPECT_EQ(mem("[{\"OBJECT_NAME\":\"ISS (ZARYA)\",\"MEAN_MOTION\":15.49}]\n").format, FileFormat::kOmmJson);
  EXPECT_EQ(mem("OBJECT_NAME,OBJECT_ID,EPOCH,MEAN_MOTION,ECCENTRICITY\nISS,1998-067A,2020-12-01,15.49,0.0001\n").format,
            FileFormat::kOmmCsv);
  EXPECT_EQ(mem("27/7/2010,00:00:00,1828.856677,255.622214,6578.281838,-73121.29371,-6693.183586,20671.91873\n").format,
            FileFormat::kTruthCsv);
}

TEST(FormatDetect, GraceL1bBothHeaders) {
  EXPECT_EQ(detectFormat(ogns::test::testData("grace_l1b/GPS1B_2007-03-21_A_02.asc")).format, FileFormat::kGraceGps1b);
  EXPECT_EQ(detectFormat(ogns::test::testData("grace_l1b/GPS1B_2023-01-01_C_04.txt")).version, "yaml");
  EXPECT_EQ(detectFormat(ogns::test::testData("grace_l1b/GNV1B_2007-03-21_A_02.asc")).format, FileFormat::kGraceGnv1b);
  EXPECT_EQ(detectFormat(ogns::test::testData("grace_l1b/GNV1B_2023-01-01_C_04.txt")).format, FileFormat::kGraceGnv1b);
}

TEST(FormatDetect, UnknownContentSaysWhatWasSeen) {
  try {
    mem("hello world\n");
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ErrorCode::kParse);
    EXPECT_NE(std::string(e.what()).find("'hello world'"), std::string::npos);
    EXPECT_EQ(e.context().file, "sample.dat");
  }
  EXPECT_THROW(mem(""), Error);
  EXPECT_THROW(mem(std::string("\x7f" "ELF\0\0\0", 7)), Error);
  EXPECT_THROW(mem("     2.10           X                                       RINEX VERSION / TYPE\n"), Error);
  EXPECT_THROW(detectFormat("/nonexistent/file.obs"), Error);
}

TEST(FormatDetectIntegration, EverySharedFile) {
  OGNS_REQUIRE_SHARED("grace-a-2007-080/graa0800.07o.gz");
  struct Case {
    const char* rel;
    FileFormat f;
    const char* version;
    bool gz;
  };
  const Case cases[] = {
      {"grace-a-2007-080/graa0800.07o.gz", FileFormat::kRinexObs, "2.10", true},
      {"grace-a-2007-080/brdc0800.07n.gz", FileFormat::kRinexNav, "2", true},
      {"grace-a-2007-080/GRAA_07_080.sp3.gz", FileFormat::kSp3, "b", true},
      {"grace-a-2007-080/cod14193.sp3.gz", FileFormat::kSp3, "c", true},
      {"grace-a-2007-080/cod14193.clk.gz", FileFormat::kRinexClock, "2.00", true},
      {"grace-b-2010-208/GRCB2080.10D", FileFormat::kCrinex, "1.0", false},
      {"grace-b-2010-208/grcb_truth.csv", FileFormat::kTruthCsv, "", false},
      {"grace-b-2010-208/COD15942.EPH", FileFormat::kSp3, "c", false},
      {"ground/arlm200a.15o", FileFormat::kRinexObs, "2.11", false},
      {"ground/arlm200a.15n", FileFormat::kRinexNav, "2.10", false},
      {"ground/07590920.05o", FileFormat::kRinexObs, "2.10", false},
      {"ground/igs15904.sp3", FileFormat::kSp3, "c", false},
      {"ground/test_input_sp3_nav_2015_200.sp3", FileFormat::kSp3, "a", false},
      {"ground/TLE_GNSS_20121101.txt", FileFormat::kTle, "3-line", false},
      {"ground/tle_sgp4.txt", FileFormat::kTle, "3-line", false},
  };
  for (const Case& c : cases) {
    const DetectedFormat d = detectFormat(ogns::test::sharedData(c.rel));
    EXPECT_EQ(d.format, c.f) << c.rel << ": " << d.describe();
    EXPECT_EQ(d.version, c.version) << c.rel;
    EXPECT_EQ(d.gzip, c.gz) << c.rel;
    EXPECT_FALSE(d.reason.empty());
  }
  EXPECT_THROW(detectFormat(ogns::test::sharedData("ground/PRSolve_Required.exp")), Error);
}

TEST(FormatDetect, ReactionWheelStepRecordCsv) {
  EXPECT_EQ(mem("# step +500 mA\ntime_s,current_mA,speed_rpm,comment\n0,0,0,x\n").format, FileFormat::kRwaStepCsv);
  EXPECT_EQ(fileFormatName(FileFormat::kRwaStepCsv), std::string("rwa_step_csv"));
  // A speed column alone is not a step record.
  EXPECT_THROW(mem("time_s,speed_rpm\n0,0\n"), Error);
}

}  // namespace
}  // namespace ogns::ingest
