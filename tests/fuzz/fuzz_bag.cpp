// libFuzzer target over the exploration bag reader (engine/record/): any
// bytes are either refused with a message and an offset inside the input,
// or read into samples; an unindexed bag read again up to the end of its
// last whole flush must give the same samples and no truncated tail. Built
// with clang (-fsanitize=fuzzer,address,undefined) under VFIX_BUILD_FUZZERS;
// replay_main.cpp drives it over the corpus in ordinary builds.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <span>
#include <string_view>

#include "record/bag_reader.hpp"

namespace {

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "fuzz_bag invariant broken: %s\n", what);
  std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace vfix::record;
  const std::span<const uint8_t> bytes(data, size);
  BagReadError error;
  const auto bag = parse_bag(bytes, "fuzz.bag", &error);
  if (!bag) {
    if (error.message.empty()) fail("refused without a message");
    if (error.offset > size) fail("refused at an offset past the input");
    if (error.file != "fuzz.bag") fail("the error does not name the file");
    return 0;
  }
  if (bag->file_bytes != size) fail("file_bytes is not the input's size");
  if (bag->used_bytes > size) fail("used_bytes past the input");
  for (const ExplorationSample& s : bag->samples)
    if (!(s.t >= 0)) fail("a sample time before 0 (ROS time is unsigned)");
  if (!bag->indexed) {
    BagReadError again_error;
    const auto again = parse_bag(bytes.first(bag->used_bytes), "fuzz.bag", &again_error);
    if (!again) fail("the recovered prefix is refused on its own");
    if (again->truncated_tail) fail("the recovered prefix still has a truncated tail");
    if (again->samples.size() != bag->samples.size()) fail("the recovered prefix reads other samples");
  }
  return 0;
}
