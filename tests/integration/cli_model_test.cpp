// `vfix run --model/--curve` and `vfix bench`, as a user runs them.
#include <gtest/gtest.h>

#include <string>

#include "run_vfix.hpp"

namespace {

using vfix::test::json_number;
using vfix::test::Result;
using vfix::test::run;

const std::string kAssets = VFIX_ASSETS;

TEST(VfixModels, RunLoadsASurfaceAndACurveOnIt) {
  const Result r = run("run --no-rt --fixture wall --seconds 0.1 --model phantom=" + kAssets +
                       "/phantom.stl,units=mm --curve path=" + kAssets +
                       "/ablation-path.csv,units=mm,on=phantom --json");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_GT(json_number(r.out, "ticks"), 0) << r.out;
}

TEST(VfixModels, MissingMeshFileIsNamed) {
  const Result r = run("run --no-rt --seconds 0.1 --model surface=/nonexistent/x.stl");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("/nonexistent/x.stl"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("model 'surface'"), std::string::npos) << r.out;
}

TEST(VfixModels, BadSpecsAreUsageErrorsThatSayWhatWasExpected) {
  Result r = run("run --seconds 0.1 --model phantom.stl");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("expected NAME=FILE"), std::string::npos) << r.out;
  r = run("run --seconds 0.1 --model s=" + kAssets + "/phantom.stl,backend=gpu");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("expected vfix, embree or cgal"), std::string::npos) << r.out;
  r = run("run --seconds 0.1 --model s=" + kAssets + "/phantom.stl,units=N");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("not a length"), std::string::npos) << r.out;
  r = run("run --seconds 0.1 --curve c=" + kAssets + "/ablation-path.csv,fit=cubic");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("expected spline, bernstein or polyline"), std::string::npos) << r.out;
}

TEST(VfixModels, UnknownCombinationIsAUsageError) {
  const Result r = run("run --seconds 0.1 --fixture wall --combine max");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("expected sum or priority"), std::string::npos) << r.out;
}

TEST(VfixModels, PriorityRunsTheDefaultScene) {
  const Result r = run("run --no-rt --seconds 0.2 --json --model surface=" + kAssets +
                       "/phantom.stl,units=mm --curve curve=" + kAssets +
                       "/ablation-path.csv,units=mm,on=surface --fixture curve_following "
                       "--fixture surface_following --combine priority "
                       "--set \"sim_master.centre=(30,30,13.5)mm\"");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_GT(json_number(r.out, "ticks"), 0) << r.out;
}

TEST(VfixModels, CurveOnAnUnknownSurfaceIsRefused) {
  const Result r = run("run --no-rt --seconds 0.1 --curve c=" + kAssets +
                       "/ablation-path.csv,on=nowhere");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("names no surface model"), std::string::npos) << r.out;
}

TEST(VfixModels, MalformedCurveNamesFileAndLine) {
  const std::string bad = ::testing::TempDir() + "/bad-curve.csv";
  FILE* f = std::fopen(bad.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fputs("x,y,z\n1,2,3\n4,five,6\n", f);
  std::fclose(f);
  const Result r = run("run --no-rt --seconds 0.1 --curve c=" + bad);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("bad-curve.csv:3"), std::string::npos) << r.out;
}

TEST(VfixBench, RunsEveryBackendAndReportsWhatItMeasured) {
  const Result r = run("bench --no-rt --sizes 2k --seconds 0.2 --free-seconds 0.1 --fixture wall --json");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* b : {"\"cgal\"", "\"embree\"", "\"vfix\""})
    EXPECT_NE(r.out.find(b), std::string::npos) << b << "\n" << r.out;
  // How many ticks a loaded machine gives is a measurement; that it ran is the test.
  EXPECT_GT(json_number(r.out, "ticks"), 0) << r.out;
  EXPECT_GT(json_number(r.out, "rate_hz"), 0) << r.out;
  EXPECT_EQ(json_number(r.out, "allocations"), 0) << r.out;
}

TEST(VfixBench, BadSizesAndBackendsAreUsageErrors) {
  Result r = run("bench --sizes 10q");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("not a triangle count"), std::string::npos) << r.out;
  r = run("bench --backends optix");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.out.find("expected cgal, embree or vfix"), std::string::npos) << r.out;
  r = run("bench --sizes 2k --fixture nothing_like_it");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("nothing_like_it"), std::string::npos) << r.out;
}

}  // namespace
