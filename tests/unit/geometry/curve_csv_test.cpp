// Target-curve CSV: every accepted form, and every error with its message.
#include "geometry/curve_csv.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

using vfix::geometry::CurveCsvError;
using vfix::geometry::CurveCsvOptions;
using vfix::geometry::CurvePoints;
using vfix::geometry::kMetres;
using vfix::geometry::kMillimetres;
using vfix::geometry::parse_curve_csv;
using vfix::geometry::read_curve_csv;
using vfix::geometry::Vec3;

CurveCsvOptions mm(std::size_t min_points = 2) {
  CurveCsvOptions o;
  o.metres_per_unit = kMillimetres;
  o.min_points = min_points;
  return o;
}

// The exact message, or a failure that shows what came instead.
void expect_error(const std::string& text, const CurveCsvOptions& options, const std::string& message) {
  try {
    parse_curve_csv(text, "path.csv", options);
    ADD_FAILURE() << "no error for:\n" << text << "\nexpected: " << message;
  } catch (const CurveCsvError& e) {
    EXPECT_EQ(std::string(e.what()), message) << "for:\n" << text;
  }
}

TEST(CurveCsv, CommaSeparatedMillimetresBecomeMetres) {
  const CurvePoints c = parse_curve_csv("1,2,3\n4.5,-5e1,6\n", "path.csv", mm());
  ASSERT_EQ(c.points.size(), 2u);
  // Converted by one multiplication, so exactly these doubles.
  EXPECT_EQ(c.points[0], Vec3(1, 2, 3) * 1e-3);
  EXPECT_EQ(c.points[1], Vec3(4.5, -50, 6) * 1e-3);
  EXPECT_EQ(c.lines, (std::vector<std::size_t>{1, 2}));
  EXPECT_TRUE(c.dropped_lines.empty());
}

TEST(CurveCsv, MetresAreTakenAsGiven) {
  CurveCsvOptions o;
  o.metres_per_unit = kMetres;
  const CurvePoints c = parse_curve_csv("0.01 0.02 0.03\n0.04 0.05 0.06\n", "p", o);
  ASSERT_EQ(c.points.size(), 2u);
  EXPECT_EQ(c.points[1], Vec3(0.04, 0.05, 0.06));
}

TEST(CurveCsv, HeaderSemicolonsBlanksCommentsCrlfAndBom) {
  const std::string text =
      "\xEF\xBB\xBFx_mm; y_mm; z_mm\r\n"
      "# digitised 2024-05-01\r\n"
      "\r\n"
      "1;2;3\r\n"
      "  +4 ;\t5 ; 6  \r\n"
      "7\t8   9\n"
      "10, 11, 12";  // no final newline
  const CurvePoints c = parse_curve_csv(text, "path.csv", mm());
  ASSERT_EQ(c.points.size(), 4u);
  EXPECT_EQ(c.points[1], Vec3(4, 5, 6) * 1e-3);
  EXPECT_EQ(c.points[3], Vec3(10, 11, 12) * 1e-3);
  EXPECT_EQ(c.lines, (std::vector<std::size_t>{4, 5, 6, 7}));
}

TEST(CurveCsv, ConsecutiveDuplicatesAreDroppedAndReported) {
  const CurvePoints c = parse_curve_csv("1,2,3\n1,2,3\n4,5,6\n4,5,6\n4,5,6\n1,2,3\n", "path.csv", mm());
  ASSERT_EQ(c.points.size(), 3u);  // the return to (1,2,3) is not consecutive: kept
  EXPECT_EQ(c.lines, (std::vector<std::size_t>{1, 3, 6}));
  EXPECT_EQ(c.dropped_lines, (std::vector<std::size_t>{2, 4, 5}));
}

TEST(CurveCsv, NonNumericFieldNamesLineColumnAndText) {
  expect_error("1,2,3\n4,5,6\n7,abc,9\n", mm(), "path.csv:3: column 2 (y): expected a number, found 'abc'");
  expect_error("1,2,3\n1.2.3,5,6\n", mm(), "path.csv:2: column 1 (x): expected a number, found '1.2.3'");
  expect_error("1,2,3\n4,5,6mm\n", mm(), "path.csv:2: column 3 (z): expected a number, found '6mm'");
}

TEST(CurveCsv, AHeaderIsOnlyAllowedFirst) {
  expect_error("1,2,3\nx,y,z\n", mm(), "path.csv:2: column 1 (x): expected a number, found 'x'");
  // Partly numeric: a broken data line, not a header.
  expect_error("x,2,3\n4,5,6\n", mm(), "path.csv:1: column 1 (x): expected a number, found 'x'");
}

TEST(CurveCsv, WrongColumnCount) {
  expect_error("1,2,3\n4,5\n", mm(), "path.csv:2: expected 3 columns (x, y, z), found 2");
  expect_error("1 2 3 4\n", mm(), "path.csv:1: expected 3 columns (x, y, z), found 4");
  expect_error("1,2,3,\n", mm(), "path.csv:1: expected 3 columns (x, y, z), found 4");
}

TEST(CurveCsv, EmptyField) {
  expect_error("1,,3\n", mm(), "path.csv:1: column 2 (y): expected a number, found an empty field");
}

TEST(CurveCsv, NanInfinityAndOverflow) {
  expect_error("1,2,3\n4,5,nan\n", mm(), "path.csv:2: column 3 (z): expected a finite number, found 'nan'");
  expect_error("1,2,3\n-inf,5,6\n", mm(), "path.csv:2: column 1 (x): expected a finite number, found '-inf'");
  expect_error("1,2,1e999\n", mm(), "path.csv:1: column 3 (z): expected a finite number, found '1e999'");
  CurveCsvOptions huge;
  huge.metres_per_unit = 1e300;
  expect_error("1,2,1e300\n", huge, "path.csv:1: the point overflows when converted to metres");
}

TEST(CurveCsv, DecimalCommasGetAHint) {
  expect_error("1,5;2;3\n", mm(),
               "path.csv:1: column 1 (x): expected a number, found '1,5' (decimal commas are not read)");
}

TEST(CurveCsv, TooFewPointsForTheFit) {
  expect_error("1,2,3\n4,5,6\n7,8,9\n", mm(11), "path.csv: expected at least 11 points, found 3");
  expect_error("", mm(), "path.csv: expected at least 2 points, found 0");
  expect_error("x,y,z\n# nothing\n", mm(1), "path.csv: expected at least 1 point, found 0");
  expect_error("1,2,3\n1,2,3\n4,5,6\n4,5,6\n", mm(3),
               "path.csv: expected at least 3 points, found 2 (after dropping 2 consecutive duplicates at lines 2, 4)");
  expect_error("1,2,3\n1,2,3\n", mm(2),
               "path.csv: expected at least 2 points, found 1 (after dropping 1 consecutive duplicate at line 2)");
}

TEST(CurveCsv, BadUnitIsAProgrammingError) {
  CurveCsvOptions o;
  o.metres_per_unit = 0;
  EXPECT_THROW(parse_curve_csv("1,2,3\n", "p", o), std::invalid_argument);
}

TEST(CurveCsv, FilesAreReadAndNamedInErrors) {
  const auto dir = std::filesystem::temp_directory_path();
  const std::string path = (dir / "vfix_curve_csv_test.csv").string();
  {
    std::ofstream out(path);
    out << "x,y,z\n0,0,0\n1,0,0\n2,1,bad\n";
  }
  try {
    read_curve_csv(path, mm());
    ADD_FAILURE() << "no error";
  } catch (const CurveCsvError& e) {
    EXPECT_EQ(std::string(e.what()), path + ":4: column 3 (z): expected a number, found 'bad'");
  }
  std::remove(path.c_str());
  try {
    read_curve_csv(path, mm());
    ADD_FAILURE() << "no error";
  } catch (const CurveCsvError& e) {
    EXPECT_EQ(std::string(e.what()), path + ": cannot open: No such file or directory");
  }
}

TEST(CurveCsv, FormatReadsBackBitForBitInMetres) {
  const std::vector<Vec3> pts = {{0.1, 1.0 / 3.0, -2e-7}, {0.123456789012345678, 1e-300, 42}, {0, 0, 0}};
  const std::string text = vfix::geometry::format_curve_csv(pts, kMetres);
  EXPECT_EQ(text.substr(0, 12), "x_m,y_m,z_m\n");
  CurveCsvOptions o;
  o.metres_per_unit = kMetres;
  const CurvePoints back = parse_curve_csv(text, "round-trip", o);
  EXPECT_EQ(back.points, pts);
}

}  // namespace
