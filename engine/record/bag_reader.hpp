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
  // false: about the whole file (it is a FIFO, it cannot be opened), not a
  // place in it; offset is 0 then.
  bool at_offset = true;
  // "file: byte 4117: expected ...", or "file: message" when !at_offset.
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
  // With truncated_tail: what is cut short at used_bytes, and what was
  // expected there ("a chunk record's data (4294967295 bytes) runs past the
  // end of the file (byte 4200)").
  std::string truncation;
  uint64_t other_messages = 0;   // on topics that are not the exploration topics, skipped
};

// [any] Reads a whole file. The path must name a regular file: a FIFO, a
// socket, a device or a directory is refused before it is opened
// (core/regular_file.hpp). A bag that is cut short before its first whole
// sample (a truncated tail and no sample read) is refused too, at the byte
// where the truncation starts: nothing in it can be read, and reporting it
// as an empty recording would hide that. One cut short after some samples
// is read up to the cut (truncated_tail; truncation_warning says so).
std::optional<ExplorationBag> read_bag(const std::filesystem::path& path, BagReadError* error);
// [any] The same on bytes in memory; `name` is what errors call the file.
// A truncated tail is never refused here, whatever was read before it (the
// recovered prefix, possibly empty).
std::optional<ExplorationBag> parse_bag(std::span<const uint8_t> bytes, std::string_view name,
                                        BagReadError* error);

// [any] For a bag read with a truncated tail: "NAME: read N samples (K whole
// chunks, to byte U); the rest, from byte U, is truncated: WHAT". Empty
// when the tail is whole.
std::string truncation_warning(const ExplorationBag& bag, std::string_view name);

}  // namespace vfix::record
