// An exploration bag as CSV, for analysis tools that do not read bags: one
// row per sample, a header row whose names carry the units. The contact and
// normal cells are empty when the tool is not in contact (read as NaN by
// numpy and pandas). Threads: [main]; allocates.
#pragma once

#include <cstdio>
#include <filesystem>
#include <optional>
#include <span>
#include <string>

#include "record/bag_reader.hpp"
#include "record/exploration_sample.hpp"

namespace vfix::record {

// The header row, without its newline.
extern const char* const kCsvHeader;

// [any] Writes the header and one row per sample; false on a write error.
bool write_csv(std::FILE* out, std::span<const ExplorationSample> samples);

struct CsvExport {
  ExplorationBag bag;  // what was read (samples included)
};

// [main] Reads `bag_path` (closed or recovered) and writes `csv_path`.
// None, with `error` naming the file and what failed, otherwise.
std::optional<CsvExport> export_csv(const std::filesystem::path& bag_path,
                                    const std::filesystem::path& csv_path, std::string* error);

}  // namespace vfix::record
