// vfix explore info BAG [--json]
// vfix explore export BAG --csv OUT.csv
//
// The exploration data set a scan recorded (docs/recording.md): what a bag
// holds, and the bag as CSV. Both read a bag the recorder closed and one it
// left behind when killed (recovered up to its last flush).
#include <algorithm>
#include <cstdio>
#include <string>

#include "cli/args.hpp"
#include "cli/commands.hpp"
#include "core/json_writer.hpp"
#include "record/bag_reader.hpp"
#include "record/csv_export.hpp"

namespace vfix::cli {

namespace {

constexpr const char* kExploreHelp =
    "\n"
    "subcommands:\n"
    "  info BAG              samples, duration, contact fraction, and whether the bag\n"
    "                        was closed (indexed) or recovered after a crash\n"
    "  export BAG --csv OUT  one row per sample: t_s, x_m, y_m, z_m, qx..qw, contact_*_m,\n"
    "                        normal_*, fx_N, fy_N, fz_N, in_contact (docs/recording.md)\n"
    "\n"
    "Exit status: 0 done; 1 the bag was refused (the message names the byte offset);\n"
    "2 bad usage.\n";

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
  const Summary s = summarise(*bag);
  if (args.flag("json")) {
    JsonWriter w;
    w.begin_object();
    w.field("file", file).field("samples", static_cast<uint64_t>(s.samples));
    w.field("duration_s", s.duration).field("contact_fraction", s.contact_fraction);
    w.field("indexed", bag->indexed).field("truncated_tail", bag->truncated_tail);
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
  std::printf("%s: %zu samples from %s (%s)\n", csv->c_str(), done->bag.samples.size(),
              args.positional()[1].c_str(), done->bag.indexed ? "indexed" : "recovered");
  return 0;
}

}  // namespace

int cmd_explore(int argc, char** argv) {
  const std::vector<OptionSpec> specs = {
      {"csv", true, false, "export: the CSV file to write"},
      {"json", false, false, "info: print the summary as JSON"},
      {"help", false, false, "show this help"},
  };
  std::string error;
  auto args = Args::parse(argc, argv, 2, specs, &error);
  if (!args) {
    std::fprintf(stderr, "vfix explore: %s\n", error.c_str());
    return 2;
  }
  if (args->flag("help") || args->positional().empty()) {
    std::printf("%s%s", usage("explore", "info|export BAG [options]", specs).c_str(), kExploreHelp);
    return args->flag("help") ? 0 : 2;
  }
  const std::string& sub = args->positional()[0];
  if (sub == "info") return explore_info(*args);
  if (sub == "export") return explore_export(*args);
  std::fprintf(stderr, "vfix explore: unknown subcommand '%s' (expected 'info' or 'export')\n", sub.c_str());
  return 2;
}

}  // namespace vfix::cli
