// Reads an exploration bag back into samples, whether the recorder closed it
// (indexed: the header points at the connection and chunk-info index) or it
// was killed (unindexed: records are scanned in order, and a half-written
// tail, the chunk and IndexData of an interrupted flush, is left out).
// Malformed input is refused with the file, the byte offset and what was
// expected there; no input makes it crash, loop or read out of bounds (the
// fuzz_bag target checks that). Threads: [any]; allocates.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "record/exploration_sample.hpp"

namespace vfix::record {

struct BagReadError {
  std::string file;     // as the caller named it
  uint64_t offset = 0;  // byte offset in the file
  std::string message;  // what was wrong and what was expected
  // "file: byte 4117: expected ...".
  std::string text() const;
};

struct ExplorationBag {
  // In recording order; contact_W and normal_W are zero when !in_contact
  // (the bag carries them only while in contact).
  std::vector<ExplorationSample> samples;
  bool indexed = false;          // false: recovered by scanning (not closed)
  uint32_t chunks = 0;           // chunks read
  uint64_t file_bytes = 0;
  uint64_t used_bytes = 0;       // up to the end of the last complete flush (recovered)
  bool truncated_tail = false;   // recovered: bytes after used_bytes were left out
  uint64_t other_messages = 0;   // on topics that are not the exploration topics, skipped
};

// [any] Reads a whole file.
std::optional<ExplorationBag> read_bag(const std::filesystem::path& path, BagReadError* error);
// [any] The same on bytes in memory; `name` is what errors call the file.
std::optional<ExplorationBag> parse_bag(std::span<const uint8_t> bytes, std::string_view name,
                                        BagReadError* error);

}  // namespace vfix::record
