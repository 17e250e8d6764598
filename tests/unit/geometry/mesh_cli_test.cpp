// `vfix mesh info` as a user runs it: reports, refusals, exit codes.
#include <gtest/gtest.h>

#include <string>

#include "run_vfix.hpp"

namespace {

using vfix::test::json_number;
using vfix::test::Result;
using vfix::test::run;

const std::string kData = VFIX_MESH_DATA_DIR;

TEST(VfixMeshCli, ReportsAGoodFile) {
  const Result r = run("mesh info " + kData + "/cube_binary_solid_header.STL");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("stl-binary"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("closed     yes"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("volume     1 m^3"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("assumed"), std::string::npos) << "the unit was not given:\n" << r.out;
}

TEST(VfixMeshCli, UnitsAndJson) {
  const Result r = run("mesh info " + kData + "/cube_30mm_binary.stl --units mm --json");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NEAR(json_number(r.out, "volume_m3"), 2.7e-5, 1e-12) << r.out;
  EXPECT_EQ(json_number(r.out, "boundary_edges"), 0) << r.out;
  EXPECT_NE(r.out.find("\"units_assumed\": false"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"warnings\": []"), std::string::npos) << r.out;
}

TEST(VfixMeshCli, WeldToleranceTakesALength) {
  const Result r = run("mesh info " + kData + "/cube_30mm_binary.stl --units mm --weld-tolerance '0.001 mm' --json");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NEAR(json_number(r.out, "weld_tolerance_m"), 1e-6, 1e-18) << r.out;
  const Result bad = run("mesh info x.stl --weld-tolerance '1 s'");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.out.find("'s' is a time (expected a length)"), std::string::npos) << bad.out;
}

TEST(VfixMeshCli, AnOpenMeshLoadsWithAWarning) {
  const Result r = run("mesh info " + kData + "/cube_open.off");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("warning: open: 4 boundary edges"), std::string::npos) << r.out;
}

TEST(VfixMeshCli, ABadFileIsRefusedWithItsPosition) {
  const Result r = run("mesh info " + kData + "/stl_binary_truncated.stl");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_EQ(r.out, "vfix mesh info: " + kData +
                       "/stl_binary_truncated.stl:byte 354: binary STL truncated: the count at "
                       "byte 80 declares 12 triangles, which need 684 bytes; the file ends after "
                       "354 bytes, inside triangle 6\n");
  const Result j = run("mesh info " + kData + "/obj_inf.obj --json");
  EXPECT_EQ(j.code, 1) << j.out;
  EXPECT_NE(j.out.find("\"where\": \"line 2\""), std::string::npos) << j.out;
}

TEST(VfixMeshCli, EveryAwkwardFileGivesAReportOrAnError) {
  for (const char* f :
       {"empty.stl", "stl_garbage.stl", "stl_huge_count.stl", "stl_binary_nan.stl",
        "obj_binary_garbage.obj", "ply_huge_count.ply", "ply_body_short.ply", "off_huge_count.off",
        "cube_ascii_crlf.stl", "cube_quads_refs.obj", "cube_binary_be.ply", "cube_comments.off"}) {
    const Result r = run("mesh info " + kData + "/" + f);
    EXPECT_TRUE(r.code == 0 || r.code == 1) << f << " exit " << r.code << "\n" << r.out;
    if (r.code == 1) {
      EXPECT_NE(r.out.find(kData + "/" + f), std::string::npos) << r.out;
    }
  }
}

TEST(VfixMeshCli, UsageErrors) {
  EXPECT_EQ(run("mesh").code, 2);
  EXPECT_EQ(run("mesh info").code, 2);
  EXPECT_EQ(run("mesh info a.stl b.stl").code, 2);
  const Result u = run("mesh info x.stl --units N");
  EXPECT_EQ(u.code, 2);
  EXPECT_NE(u.out.find("--units 'N' is a force (expected a length: m, cm, mm, ...)"),
            std::string::npos) << u.out;
  const Result s = run("mesh inof x.stl");
  EXPECT_EQ(s.code, 2);
  EXPECT_NE(s.out.find("unknown subcommand 'inof'"), std::string::npos) << s.out;
  const Result h = run("mesh --help");
  EXPECT_EQ(h.code, 0);
  EXPECT_NE(h.out.find("--units mm"), std::string::npos) << h.out;
  EXPECT_NE(run("help").out.find("mesh"), std::string::npos);
}

}  // namespace
