// Target curves from text: one point per line, "x,y,z" (or ';' or blank
// separated), an optional header line, '#' comments. The caller says what
// unit the file is in; points come out in metres, converted once here.
//
// [main/modeler] only: reading allocates and throws.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "geometry/mesh.hpp"

namespace vfix::geometry {

// Metres per file unit.
inline constexpr double kMetres = 1.0;
inline constexpr double kMillimetres = 1e-3;

struct CurveCsvOptions {
  double metres_per_unit = kMillimetres;
  // The fewest points the caller's fit needs (after duplicates are dropped);
  // fewer is an error naming the file.
  std::size_t min_points = 2;
  // A point within this distance (m) of the previous kept point is a
  // consecutive duplicate: a digitiser held still. It is dropped, because a
  // zero chord would give two data points the same curve parameter.
  double duplicate_tolerance = 1e-9;
};

struct CurvePoints {
  std::vector<Vec3> points;              // m
  std::vector<std::size_t> lines;        // 1-based source line of each point
  std::vector<std::size_t> dropped_lines;  // lines dropped as consecutive duplicates
};

// Every message begins "<name>:<line>: " (or "<name>: " when it is about the
// whole file) and says what was expected.
class CurveCsvError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// `name` is used only in messages (the file name, or "<string>").
CurvePoints parse_curve_csv(std::string_view text, std::string_view name,
                            const CurveCsvOptions& options = {});
CurvePoints read_curve_csv(const std::string& path, const CurveCsvOptions& options = {});

// Writes "x,y,z" lines in the given unit with a header, full precision, so
// that read_curve_csv() gives back the same doubles for kMetres.
std::string format_curve_csv(const std::vector<Vec3>& points, double metres_per_unit);

}  // namespace vfix::geometry
