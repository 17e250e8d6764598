// vfix explore info BAG [--json]
// vfix explore export BAG --csv OUT.csv
// vfix explore calibrate BAG --surface MESH [--units mm] [--radius R] [--json]
//
// The exploration data set a scan recorded (docs/recording.md): what a bag
// holds, and the bag as CSV. Both read a bag the recorder closed and one it
// left behind when killed (recovered up to its last flush).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <optional>
#include <string>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "core/json_writer.hpp"
#include "record/bag_reader.hpp"
#include "record/csv_export.hpp"
#include "explore/probe_calibration.hpp"
#include "geometry/mesh_io.hpp"
#include "model/model.hpp"

namespace vfix::cli {

namespace {

constexpr const char* kExploreHelp =
    "\n"
    "subcommands:\n"
    "  info BAG              samples, duration, contact fraction, and whether the bag\n"
    "                        was closed (indexed) or recovered after a crash\n"
    "  export BAG --csv OUT  one row per sample: t_s, x_m, y_m, z_m, qx..qw, contact_*_m,\n"
    "                        normal_*, fx_N, fy_N, fz_N, in_contact (docs/recording.md)\n"
    "  calibrate BAG --surface MESH [--units mm] [--radius 3mm]\n"
    "                        the probe's effective radius and the force sensor's bias from\n"
    "                        a scan over a surface of known shape and pose (NLopt BOBYQA;\n"
    "                        docs/exploration.md)\n"
    "\n"
    "BAG must be a regular file: a FIFO, socket, device or directory is refused\n"
    "before it is opened. A bag cut short (a recording killed mid-flush) is read\n"
    "up to its last whole flush, with a warning on stderr saying how many samples\n"
    "were read and where and how the rest is truncated; one cut short before its\n"
    "first whole sample has nothing to read and is refused.\n"
    "\n"
    "Exit status: 0 done (a truncated tail only warns); 1 the bag was refused, or\n"
    "has no readable sample (the message names the byte offset and what was\n"
    "expected there); 2 bad usage.\n";

// A bag read with a truncated tail: the samples before it are good, and
// the user is told what was left out (exit 0: this is how a recording
// killed mid-flush is recovered, docs/recording.md).
void warn_truncated(const char* command, const std::string& file, const record::ExplorationBag& bag) {
  if (bag.truncated_tail)
    std::fprintf(stderr, "vfix explore %s: warning: %s\n", command,
                 record::truncation_warning(bag, file).c_str());
}

struct Summary {
  std::size_t samples = 0;
  double duration = 0;  // s, first to last stamp
  double contact_fraction = 0;
};

Summary summarise(const record::ExplorationBag& bag) {
  Summary s;
  s.samples = bag.samples.size();
  if (s.samples == 0) return s;
  s.duration = bag.samples.back().t - bag.samples.front().t;
  const auto contacts = std::count_if(bag.samples.begin(), bag.samples.end(),
                                      [](const record::ExplorationSample& x) { return x.in_contact; });
  s.contact_fraction = static_cast<double>(contacts) / static_cast<double>(s.samples);
  return s;
}

std::string state_text(const record::ExplorationBag& bag) {
  if (bag.indexed) return "indexed (closed)";
  std::string t = "recovered (not closed: read up to its last flush";
  if (bag.truncated_tail)
    t += "; " + std::to_string(bag.file_bytes - bag.used_bytes) + " bytes of an interrupted flush left out";
  return t + ")";
}

int explore_info(const Args& args) {
  if (args.positional().size() != 2) {
    std::fprintf(stderr, "vfix explore info: expected one BAG (got %zu)\n", args.positional().size() - 1);
    return 2;
  }
  const std::string file = args.positional()[1];
  record::BagReadError error;
  const auto bag = record::read_bag(file, &error);
  if (!bag) {
    std::fprintf(stderr, "vfix explore info: %s\n", error.text().c_str());
    return 1;
  }
  warn_truncated("info", file, *bag);
  const Summary s = summarise(*bag);
  if (args.flag("json")) {
    JsonWriter w;
    w.begin_object();
    w.field("file", file).field("samples", static_cast<uint64_t>(s.samples));
    w.field("duration_s", s.duration).field("contact_fraction", s.contact_fraction);
    w.field("indexed", bag->indexed).field("truncated_tail", bag->truncated_tail);
    w.field("used_bytes", bag->used_bytes).field("truncation", bag->truncation);
    w.field("chunks", static_cast<uint64_t>(bag->chunks)).field("bytes", bag->file_bytes);
    w.end_object();
    std::printf("%s\n", w.str().c_str());
    return 0;
  }
  std::printf("%s\n", file.c_str());
  std::printf("  state     %s\n", state_text(*bag).c_str());
  std::printf("  samples   %zu\n", s.samples);
  std::printf("  duration  %.3f s\n", s.duration);
  if (s.duration > 0)
    std::printf("  rate      %.1f Hz\n", static_cast<double>(s.samples - 1) / s.duration);
  std::printf("  contact   %.1f %% of the samples\n", 100 * s.contact_fraction);
  std::printf("  chunks    %u, %llu bytes\n", bag->chunks, static_cast<unsigned long long>(bag->file_bytes));
  if (bag->other_messages)
    std::printf("  other     %llu messages on other topics, skipped\n",
                static_cast<unsigned long long>(bag->other_messages));
  return 0;
}

int explore_export(const Args& args) {
  if (args.positional().size() != 2) {
    std::fprintf(stderr, "vfix explore export: expected one BAG (got %zu)\n", args.positional().size() - 1);
    return 2;
  }
  const auto csv = args.value("csv");
  if (!csv) {
    std::fprintf(stderr, "vfix explore export: --csv OUT.csv is required\n");
    return 2;
  }
  std::string error;
  const auto done = record::export_csv(args.positional()[1], *csv, &error);
  if (!done) {
    std::fprintf(stderr, "vfix explore export: %s\n", error.c_str());
    return 1;
  }
  warn_truncated("export", args.positional()[1], done->bag);
  std::printf("%s: %zu samples from %s (%s)\n", csv->c_str(), done->bag.samples.size(),
              args.positional()[1].c_str(), done->bag.indexed ? "indexed" : "recovered");
  return 0;
}

// "3mm", "0.003", "3 mm": a length in m; nullopt when it is not one.
std::optional<double> length_of(const std::string& text) {
  char* end = nullptr;
  const double x = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || !std::isfinite(x) || x < 0) return std::nullopt;
  std::string unit(end);
  unit.erase(std::remove(unit.begin(), unit.end(), ' '), unit.end());
  if (unit.empty() || unit == "m") return x;
  if (unit == "mm") return x * 1e-3;
  if (unit == "cm") return x * 1e-2;
  if (unit == "um") return x * 1e-6;
  return std::nullopt;
}

int explore_calibrate(const Args& args) {
  if (args.positional().size() != 2) {
    std::fprintf(stderr, "vfix explore calibrate: expected one BAG (got %zu)\n",
                 args.positional().size() - 1);
    return 2;
  }
  const auto surface_path = args.value("surface");
  if (!surface_path) {
    std::fprintf(stderr, "vfix explore calibrate: --surface MESH (the surface scanned, in the "
                         "slave's frame) is required\n");
    return 2;
  }
  geometry::LoadOptions lo;
  const std::string units = args.value("units").value_or("mm");
  const std::optional<double> unit = length_of("1" + units);
  if (!unit) {
    std::fprintf(stderr, "vfix explore calibrate: --units: expected m, cm, mm or um, got '%s'\n",
                 units.c_str());
    return 2;
  }
  lo.metres_per_unit = *unit;
  lo.units_name = units;
  lo.units_given = true;
  explore::CalibrationOptions co;
  if (const auto r = args.value("radius")) {
    const std::optional<double> radius = length_of(*r);
    if (!radius || *radius > co.max_radius) {
      std::fprintf(stderr, "vfix explore calibrate: --radius: expected a length from 0 to 20 mm, "
                           "got '%s'\n", r->c_str());
      return 2;
    }
    co.estimator.probe_radius = *radius;
  }
  geometry::MeshLoadError merr;
  const auto mesh = geometry::load_mesh(*surface_path, lo, &merr);
  if (!mesh) {
    std::fprintf(stderr, "vfix explore calibrate: %s\n", merr.text().c_str());
    return 1;
  }
  record::BagReadError berr;
  const auto bag = record::read_bag(args.positional()[1], &berr);
  if (!bag) {
    std::fprintf(stderr, "vfix explore calibrate: %s\n", berr.text().c_str());
    return 1;
  }
  warn_truncated("calibrate", args.positional()[1], *bag);
  std::vector<explore::ExplorationSample> samples;
  samples.reserve(bag->samples.size());
  for (const record::ExplorationSample& r : bag->samples) {
    explore::ExplorationSample s;
    s.t = r.t;
    s.tool_W = record::to_vec3(r.tool_position_W);
    s.force_W = record::to_vec3(r.force_W);
    samples.push_back(s);
  }
  try {
    const auto snapshot = model::build_surface(mesh->mesh, model::SurfaceBackend::kVfix);
    const explore::CalibrationResult c = explore::calibrate_probe(samples, *snapshot->query, co);
    if (args.flag("json")) {
      JsonWriter w;
      w.begin_object()
          .field("probe_radius_m", c.probe_radius)
          .key("sensor_bias_N")
          .begin_array()
          .value(c.sensor_bias.x())
          .value(c.sensor_bias.y())
          .value(c.sensor_bias.z())
          .end_array()
          .field("rms_before_m", c.rms_before)
          .field("rms_after_m", c.rms_after)
          .field("contact_points", static_cast<uint64_t>(c.contact_samples))
          .field("free_samples", static_cast<uint64_t>(c.free_samples))
          .field("evaluations", static_cast<int64_t>(c.evaluations))
          .field("status", c.status)
          .end_object();
      std::printf("%s\n", w.str().c_str());
    } else {
      std::printf("probe radius   %.4f mm (effective, at the force the scan held)\n"
                  "sensor bias    (%.4f, %.4f, %.4f) N\n"
                  "contact RMS    %.4f mm -> %.4f mm to %s\n"
                  "data           %zu contact points, %zu free readings; NLopt BOBYQA %d "
                  "evaluations, %s\n",
                  c.probe_radius * 1e3, c.sensor_bias.x(), c.sensor_bias.y(), c.sensor_bias.z(),
                  c.rms_before * 1e3, c.rms_after * 1e3, surface_path->c_str(), c.contact_samples,
                  c.free_samples, c.evaluations, c.status.c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vfix explore calibrate: %s: %s\n", args.positional()[1].c_str(), e.what());
    return 1;
  }
  return 0;
}

}  // namespace

int cmd_explore(int argc, char** argv) {
  const std::vector<OptionSpec> specs = {
      {"csv", true, false, "export: the CSV file to write"},
      {"json", false, false, "info, calibrate: print the result as JSON"},
      {"surface", true, false, "calibrate: the mesh of the surface the scan touched"},
      {"units", true, false, "calibrate: the mesh file's unit (default mm)"},
      {"radius", true, false, "calibrate: the nominal probe radius, the search's start (3mm)"},
      {"help", false, false, "show this help"},
  };
  std::string error;
  auto args = Args::parse(argc, argv, 2, specs, &error);
  if (!args) {
    std::fprintf(stderr, "vfix explore: %s\n", error.c_str());
    return 2;
  }
  if (args->flag("help") || args->positional().empty()) {
    std::printf("%s%s", usage("explore", "info|export|calibrate BAG [options]", specs).c_str(), kExploreHelp);
    return args->flag("help") ? 0 : 2;
  }
  const std::string& sub = args->positional()[0];
  if (sub == "info") return explore_info(*args);
  if (sub == "export") return explore_export(*args);
  if (sub == "calibrate") return explore_calibrate(*args);
  std::fprintf(stderr,
               "vfix explore: unknown subcommand '%s' (expected 'info', 'export' or 'calibrate')\n",
               sub.c_str());
  return 2;
}

}  // namespace vfix::cli
