// vfix register --fixed A --moving B [--method rigid|affine|nonrigid] [--out C]
//               [--json] [--plot out.png] [--units U] [CPD options]
//
// Coherent point drift (register/cpd.hpp) from the command line: moves the
// moving set onto the fixed one, reports how far it moved and how well it
// fits, and writes the moved set back in its own format and order (--out)
// and a before/after picture (--plot).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <optional>
#include <string>
#include <unordered_set>
#include <vector>

#include <Eigen/Geometry>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "cli/nearest_points.hpp"
#include "cli/register_plot.hpp"
#include "core/json_writer.hpp"
#include "core/regular_file.hpp"
#include "core/units.hpp"
#include "geometry/point_io.hpp"
#include "register/cpd.hpp"

namespace vfix::cli {

// Named, not only anonymous: unity builds merge this file with the other
// commands, whose anonymous helpers have the same names.
namespace register_cmd {
namespace {

using geometry::PointFile;
using geometry::Vec3;

constexpr std::size_t kMinPoints = 3;  // fewer fixes no rigid transform
constexpr double kProgressPeriod = 0.5;  // s between progress lines on stderr

constexpr const char* kHelpTail =
    "\n"
    "Files: x y z text (.xyz .txt .csv .pts: blank- or comma-separated, '#'\n"
    "comments, an optional first line of column names), PLY point clouds (a\n"
    "vertex element; ASCII or binary), meshes (.stl .obj .off, .ply with faces:\n"
    "their vertices are the points). Files carry no unit: --units (default mm).\n"
    "\n"
    "--out writes the moved set in the moving file's format and order: the same\n"
    "text with the numbers replaced, a PLY cloud, the mesh with its triangles.\n"
    "RMS: the root mean square distance from each moving point to its nearest\n"
    "fixed point, before and after, in mm.\n"
    "\n"
    "Exit status: 0 registered; 1 a file was refused (the message names the\n"
    "file and the line or byte offset) or the registration failed; 2 bad usage.\n";

const char* method_name(reg::CpdMethod m) {
  switch (m) {
    case reg::CpdMethod::rigid: return "rigid";
    case reg::CpdMethod::affine: return "affine";
    case reg::CpdMethod::nonrigid: return "nonrigid";
  }
  return "?";
}

const char* kind_key(geometry::PointFileKind k) {
  switch (k) {
    case geometry::PointFileKind::xyz: return "xyz";
    case geometry::PointFileKind::ply_cloud: return "ply-cloud";
    case geometry::PointFileKind::mesh: return "mesh";
  }
  return "?";
}

const char* kind_name(geometry::PointFileKind k) {
  switch (k) {
    case geometry::PointFileKind::xyz: return "points";
    case geometry::PointFileKind::ply_cloud: return "point cloud";
    case geometry::PointFileKind::mesh: return "mesh vertices";
  }
  return "?";
}

struct KeyHash {
  std::size_t operator()(const Vec3& p) const noexcept {
    const std::hash<double> h;
    return h(p.x()) ^ (h(p.y()) * 0x9E3779B97F4A7C15ULL) ^ (h(p.z()) * 0xC2B2AE3D27D4EB4FULL);
  }
};
struct KeyEq {
  bool operator()(const Vec3& a, const Vec3& b) const noexcept { return a == b; }
};

// What CPD gets of a file: its distinct points (an STL repeats each vertex
// for every triangle around it), at most `max` of them, evenly through the
// file. The transform then moves all of them, repeats included.
std::vector<Vec3> registration_points(const std::vector<Vec3>& pts, std::size_t max,
                                      std::size_t* distinct) {
  std::unordered_set<Vec3, KeyHash, KeyEq> seen;
  seen.reserve(pts.size());
  std::vector<Vec3> unique;
  unique.reserve(pts.size());
  for (const Vec3& p : pts)
    if (seen.insert(p).second) unique.push_back(p);
  *distinct = unique.size();
  if (max == 0 || unique.size() <= max) return unique;
  std::vector<Vec3> sampled;
  sampled.reserve(max);
  for (std::size_t i = 0; i < max; ++i) sampled.push_back(unique[i * unique.size() / max]);
  return sampled;
}

reg::Points to_matrix(const std::vector<Vec3>& v) {
  reg::Points m(static_cast<Eigen::Index>(v.size()), 3);
  for (std::size_t i = 0; i < v.size(); ++i) m.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
  return m;
}

std::vector<Vec3> to_vector(const reg::Points& m) {
  std::vector<Vec3> v(static_cast<std::size_t>(m.rows()));
  for (Eigen::Index i = 0; i < m.rows(); ++i) v[static_cast<std::size_t>(i)] = m.row(i).transpose();
  return v;
}

// Myronenko's normalisation scale (RMS radius about the mean), to show the
// normalised sigma of the progress callback in millimetres.
double rms_radius(const std::vector<Vec3>& v) {
  Vec3 mean = Vec3::Zero();
  for (const Vec3& p : v) mean += p;
  mean /= static_cast<double>(v.size());
  double s = 0;
  for (const Vec3& p : v) s += (p - mean).squaredNorm();
  return std::sqrt(s / static_cast<double>(v.size()));
}

// Extensions that hold the same format: --out must be one of the moving
// file's, as it is written in the moving file's format.
bool same_format(const std::string& out_ext, const PointFile& moving) {
  if (geometry::is_xyz_extension(out_ext) && moving.kind == geometry::PointFileKind::xyz) return true;
  return out_ext == moving.extension;
}

std::string lower_extension(const std::string& path) {
  std::string e = std::filesystem::path(path).extension().string();
  if (!e.empty()) e.erase(0, 1);
  for (char& c : e)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return e;
}

struct Loaded {
  std::string file;
  PointFile pf;
  std::vector<Vec3> used;  // what CPD registers
  std::size_t distinct = 0;
};

void set_json(JsonWriter& w, const char* key, const Loaded& l) {
  w.key(key).begin_object();
  w.field("file", l.file).field("format", l.pf.format).field("kind", kind_key(l.pf.kind));
  w.field("points", static_cast<uint64_t>(l.pf.points.size()));
  w.field("distinct", static_cast<uint64_t>(l.distinct));
  w.field("registered", static_cast<uint64_t>(l.used.size()));
  w.end_object();
}

void matrix_json(JsonWriter& w, const char* key, const reg::Mat3& m) {
  w.key(key).begin_array();
  for (int r = 0; r < 3; ++r) {
    w.begin_array();
    for (int c = 0; c < 3; ++c) w.value(m(r, c));
    w.end_array();
  }
  w.end_array();
}

std::string fmt(const char* f, double x) {
  char b[64];
  std::snprintf(b, sizeof b, f, x);
  return b;
}

int usage_error(const std::string& m) {
  std::fprintf(stderr, "vfix register: %s\n", m.c_str());
  return 2;
}

// What the command line asks for.
struct Request {
  std::string fixed_file, moving_file;
  reg::CpdOptions cpd;
  double max_points = 0;  // 0: all
  std::string units_name = "mm";
  double metres_per_unit = 1e-3;
  bool json = false, quiet = false;
  std::optional<std::string> out_file, plot_file;
};

// The request, or the exit status of a usage error.
std::optional<int> parse_request(const Args& args, Request& q) {
  if (!args.positional().empty())
    return usage_error("unexpected argument '" + args.positional().front() +
                       "' (the files are given with --fixed and --moving)");
  const auto fixed_file = args.value("fixed"), moving_file = args.value("moving");
  if (!fixed_file || !moving_file)
    return usage_error(std::string("expected --fixed FILE and --moving FILE (missing ") +
                       (!fixed_file ? "--fixed" : "--moving") + "); see `vfix register --help`");
  q.fixed_file = *fixed_file;
  q.moving_file = *moving_file;

  reg::CpdOptions& o = q.cpd;
  o.method = reg::CpdMethod::rigid;
  if (auto m = args.value("method")) {
    if (*m == "rigid") o.method = reg::CpdMethod::rigid;
    else if (*m == "affine") o.method = reg::CpdMethod::affine;
    else if (*m == "nonrigid" || *m == "non-rigid") o.method = reg::CpdMethod::nonrigid;
    else return usage_error("--method '" + *m + "': expected rigid, affine or nonrigid");
  }
  std::string why;
  const auto number = [&](const char* name, double lo, double hi, double& out) {
    if (auto x = args.number(name, lo, hi, &why)) out = *x;
    return why.empty();
  };
  double iters = o.max_iterations;
  if (!number("w", 0, 0.99, o.w) || !number("beta", 1e-6, 1e6, o.beta) ||
      !number("lambda", 1e-9, 1e9, o.lambda) || !number("max-iterations", 1, 1e6, iters) ||
      !number("tolerance", 0, 1, o.tolerance) || !number("max-points", 0, 1e9, q.max_points))
    return usage_error(why);
  if (iters != std::floor(iters)) return usage_error("option '--max-iterations': expected a whole number");
  o.max_iterations = static_cast<int>(iters);
  o.scale = !args.flag("no-scale");

  if (auto u = args.value("units")) {
    const auto unit = units::parse(*u, &why);
    if (!unit) return usage_error("--units '" + *u + "': " + why);
    if (unit->dim != units::Dimension{1, 0, 0, 0} || !(unit->scale > 0))
      return usage_error("--units '" + *u + "' is " + units::describe(unit->dim) +
                         " (expected a length: m, cm, mm, ...)");
    q.units_name = *u;
    q.metres_per_unit = unit->scale;
  }
  q.json = args.flag("json");
  q.quiet = args.flag("quiet");
  q.out_file = args.value("out");
  q.plot_file = args.value("plot");
  if (q.plot_file && lower_extension(*q.plot_file) != "png")
    return usage_error("--plot '" + *q.plot_file + "': expected a .png file");
  // Outputs that exist must be regular files, said before the registration
  // runs (a FIFO would block the write; /dev/null would be replaced).
  for (const auto& [flag, file] : {std::pair{"out", q.out_file}, {"plot", q.plot_file}})
    if (file)
      if (const std::optional<FileError> bad = check_output_file(*file))
        return usage_error(std::string("--") + flag + " '" + *file + "': " + bad->message);
  return std::nullopt;
}

// Both files, read before any work so that a bad one is refused at once;
// the exit status when one is.
std::optional<int> load_sets(const Request& q, Loaded& fixed, Loaded& moving) {
  geometry::PointLoadOptions lo;
  lo.metres_per_unit = q.metres_per_unit;
  lo.min_points = kMinPoints;
  fixed = Loaded{q.fixed_file, {}, {}, 0};
  moving = Loaded{q.moving_file, {}, {}, 0};
  for (Loaded* l : {&fixed, &moving}) {
    geometry::MeshLoadError e;
    auto pf = geometry::load_points(l->file, lo, &e);
    if (!pf) {
      if (q.json) {
        // As `vfix mesh info --json` refuses: a script reads why from stdout.
        JsonWriter w;
        w.begin_object().key("error").begin_object();
        w.field("file", e.file).field("where", e.where).field("message", e.message);
        w.field("text", e.text()).end_object().end_object();
        std::printf("%s\n", w.str().c_str());
      }
      std::fprintf(stderr, "vfix register: %s\n", e.text().c_str());
      return 1;
    }
    for (const auto& wmsg : pf->warnings)
      std::fprintf(stderr, "vfix register: warning: %s: %s\n", l->file.c_str(), wmsg.c_str());
    l->pf = std::move(*pf);
    l->used = registration_points(l->pf.points, static_cast<std::size_t>(q.max_points), &l->distinct);
    if (l->distinct < kMinPoints) {
      std::fprintf(stderr, "vfix register: %s: %zu distinct points (expected at least %zu)\n",
                   l->file.c_str(), l->distinct, kMinPoints);
      return 1;
    }
  }
  if (q.out_file && !same_format(lower_extension(*q.out_file), moving.pf))
    return usage_error("--out '" + *q.out_file + "': expected the moving set's format (." +
                       moving.pf.extension + "), in which it is written");
  return std::nullopt;
}

// Registers, with progress on stderr (stdout may be the JSON): a line at
// most every kProgressPeriod, and none for a run shorter than that. False
// (and the reason on stderr) when CPD fails.
bool register_sets(const Request& q, const Loaded& fixed, const Loaded& moving, reg::CpdResult& r) {
  reg::CpdOptions o = q.cpd;
  const double x_scale = rms_radius(fixed.used);
  const auto start = std::chrono::steady_clock::now();
  double next_report = kProgressPeriod;
  if (!q.quiet) {
    o.on_iteration = [&](const reg::CpdProgress& p) {
      const double t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      if (t < next_report) return;
      next_report = t + kProgressPeriod;
      std::fprintf(stderr, "vfix register: iteration %d, sigma %.4g mm, change %.3g (%.1f s)\n",
                   p.iteration, std::sqrt(p.sigma2) * x_scale * 1e3, p.change, t);
    };
  }
  try {
    r = reg::cpd_register(to_matrix(fixed.used), to_matrix(moving.used), o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vfix register: registration failed: %s\n", e.what());
    return false;
  }
  return true;
}

// The fit's figures, as the report gives them.
struct Fit {
  double rms_before_mm = 0, rms_after_mm = 0, sigma2_mm2 = 0;
};

void print_json(const Request& q, const Loaded& fixed, const Loaded& moving,
                const reg::CpdResult& r, const Fit& fit) {
  const reg::CpdTransform& T = r.transform;
  JsonWriter w;
  w.begin_object();
  w.field("method", method_name(q.cpd.method)).field("units", q.units_name);
  set_json(w, "fixed", fixed);
  set_json(w, "moving", moving);
  w.field("iterations", r.iterations).field("converged", r.converged);
  w.field("seconds", r.seconds).field("sigma2_mm2", fit.sigma2_mm2);
  w.field("rms_before_mm", fit.rms_before_mm).field("rms_after_mm", fit.rms_after_mm);
  w.field("e_step_used", r.e_step_used).field("m_step_used", r.m_step_used);
  w.key("transform").begin_object();
  switch (T.kind()) {
    case reg::CpdTransform::Kind::identity: w.field("kind", "identity"); break;
    case reg::CpdTransform::Kind::rigid:
      w.field("kind", "rigid").field("scale", T.scale());
      matrix_json(w, "rotation", T.rotation());
      break;
    case reg::CpdTransform::Kind::affine:
      w.field("kind", "affine");
      matrix_json(w, "linear", T.linear());
      break;
    case reg::CpdTransform::Kind::nonrigid:
      w.field("kind", "nonrigid").field("centres", static_cast<int64_t>(T.centre_count()));
      break;
  }
  if (T.kind() == reg::CpdTransform::Kind::rigid || T.kind() == reg::CpdTransform::Kind::affine) {
    w.key("translation_mm").begin_array();
    for (int k = 0; k < 3; ++k) w.value(T.translation()[k] * 1e3);
    w.end_array();
  }
  w.end_object();
  if (q.out_file) w.field("out", *q.out_file);
  else w.key("out").null();
  if (q.plot_file) w.field("plot", *q.plot_file);
  else w.key("plot").null();
  w.end_object();
  std::printf("%s\n", w.str().c_str());
}

void print_text(const Request& q, const Loaded& fixed, const Loaded& moving,
                const reg::CpdResult& r, const Fit& fit) {
  const reg::CpdTransform& T = r.transform;
  const auto describe = [](const Loaded& l) {
    std::string s = l.file + " (" + l.pf.format + ", " + std::to_string(l.pf.points.size()) + " " +
                    kind_name(l.pf.kind);
    if (l.distinct != l.pf.points.size()) s += ", " + std::to_string(l.distinct) + " distinct";
    if (l.used.size() != l.distinct) s += ", " + std::to_string(l.used.size()) + " registered";
    return s + ")";
  };
  std::printf("vfix register: %s, units %s\n", method_name(q.cpd.method), q.units_name.c_str());
  std::printf("  fixed       %s\n", describe(fixed).c_str());
  std::printf("  moving      %s\n", describe(moving).c_str());
  std::printf("  iterations  %d (%s)\n", r.iterations,
              r.converged ? "converged" : "stopped at --max-iterations");
  std::printf("  time        %.3f s\n", r.seconds);
  std::printf("  sigma^2     %s mm^2\n", fmt("%.4g", fit.sigma2_mm2).c_str());
  std::printf("  RMS         %s mm before, %s mm after (to the nearest fixed point)\n",
              fmt("%.4g", fit.rms_before_mm).c_str(), fmt("%.4g", fit.rms_after_mm).c_str());
  std::printf("  E-step      %s\n", r.e_step_used.c_str());
  std::printf("  M-step      %s\n", r.m_step_used.c_str());
  if (T.kind() == reg::CpdTransform::Kind::rigid) {
    const Eigen::AngleAxisd aa(T.rotation());
    std::printf("  transform   scale %.6g, rotation %.4g deg about (%.3f, %.3f, %.3f), "
                "translation (%.4g, %.4g, %.4g) mm\n",
                T.scale(), aa.angle() * 180.0 / 3.14159265358979323846, aa.axis().x(), aa.axis().y(),
                aa.axis().z(), T.translation().x() * 1e3, T.translation().y() * 1e3,
                T.translation().z() * 1e3);
  } else if (T.kind() == reg::CpdTransform::Kind::affine) {
    const reg::Mat3& B = T.linear();
    std::printf("  transform   B = [%.5g %.5g %.5g; %.5g %.5g %.5g; %.5g %.5g %.5g], "
                "t = (%.4g, %.4g, %.4g) mm\n",
                B(0, 0), B(0, 1), B(0, 2), B(1, 0), B(1, 1), B(1, 2), B(2, 0), B(2, 1), B(2, 2),
                T.translation().x() * 1e3, T.translation().y() * 1e3, T.translation().z() * 1e3);
  } else if (T.kind() == reg::CpdTransform::Kind::nonrigid) {
    std::printf("  transform   non-rigid, %lld kernel centres\n",
                static_cast<long long>(T.centre_count()));
  }
  if (q.out_file) std::printf("  wrote       %s\n", q.out_file->c_str());
  if (q.plot_file) std::printf("  plot        %s\n", q.plot_file->c_str());
}

int run(const Args& args) {
  Request q;
  if (const auto status = parse_request(args, q)) return *status;
  Loaded fixed, moving;
  if (const auto status = load_sets(q, fixed, moving)) return *status;

  reg::CpdResult r;
  if (!register_sets(q, fixed, moving, r)) return 1;
  const std::vector<Vec3> moved = to_vector(r.transform.apply(to_matrix(moving.pf.points)));
  for (const Vec3& p : moved)
    if (!p.allFinite()) {
      // A diverged fit would otherwise be written out as "nan" coordinates.
      std::fprintf(stderr, "vfix register: registration failed: the transform moves points to "
                           "non-finite coordinates (try --method rigid, or a larger --lambda)\n");
      return 1;
    }

  const reg::KdTree nearest(to_matrix(fixed.pf.points));
  const Fit fit{rms_to_nearest(moving.pf.points, nearest) * 1e3, rms_to_nearest(moved, nearest) * 1e3,
                r.sigma2 * 1e6};

  std::string why;
  if (q.out_file && !geometry::write_points(*q.out_file, moving.pf, moved, q.metres_per_unit, &why)) {
    std::fprintf(stderr, "vfix register: %s\n", why.c_str());
    return 1;
  }
  if (q.plot_file) {
    const RgbImage img = plot_registration(fixed.pf.points, moving.pf.points, moved);
    if (!write_png(*q.plot_file, img, &why)) {
      std::fprintf(stderr, "vfix register: %s\n", why.c_str());
      return 1;
    }
  }
  if (q.json) print_json(q, fixed, moving, r, fit);
  else print_text(q, fixed, moving, r, fit);
  return 0;
}

}  // namespace
}  // namespace register_cmd

int cmd_register(int argc, char** argv) {
  const std::vector<OptionSpec> specs = {
      {"fixed", true, false, "the fixed set (points or a mesh): the target"},
      {"moving", true, false, "the moving set, moved onto the fixed one"},
      {"method", true, false, "rigid (default), affine or nonrigid"},
      {"out", true, false, "write the moved set here, in the moving file's format and order"},
      {"json", false, false, "print the result as one JSON object"},
      {"plot", true, false, "draw the sets before and after into this PNG"},
      {"units", true, false, "the files' length unit (m, cm, mm, ...); default mm"},
      {"w", true, false, "outlier weight in [0, 0.99]; default 0"},
      {"beta", true, false, "nonrigid: kernel width, normalised units; default 2"},
      {"lambda", true, false, "nonrigid: smoothness weight; default 2"},
      {"max-iterations", true, false, "stop after this many iterations; default 150"},
      {"tolerance", true, false, "stop when the relative change of the NLL is below; default 1e-5"},
      {"no-scale", false, false, "rigid: keep the scale at 1"},
      {"max-points", true, false, "register at most this many points of each set (0: all)"},
      {"quiet", false, false, "no progress lines on stderr"},
      {"help", false, false, "show this help"},
  };
  std::string error;
  auto args = Args::parse(argc, argv, 2, specs, &error);
  if (!args) {
    std::fprintf(stderr, "vfix register: %s\n", error.c_str());
    return 2;
  }
  if (args->flag("help")) {
    std::printf("%s%s",
                usage("register", "--fixed FILE --moving FILE [--method M] [--out FILE] [options]", specs)
                    .c_str(),
                register_cmd::kHelpTail);
    return 0;
  }
  return register_cmd::run(*args);
}

}  // namespace vfix::cli
