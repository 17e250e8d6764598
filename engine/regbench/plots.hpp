// The registration benchmark's figures (`vfix bench registration --plots
// DIR`), drawn with study/raster.hpp's primitives, so that no plotting
// library is needed:
//  - registration-bench-in.png: e_in per case, a colour per method, on a
//    log axis from 0.05 to 50 mm, with the 1 mm line (the success rule's)
//    and each method's median as a dashed line of its colour;
//  - registration-bench-out.png: e_out / e0_out per case and method on a log
//    axis from 0.1 to 100, with the goal's 1.1 line and the medians, over the
//    cases whose e0_out is at least kRatioFloor (the rest are counted in
//    the caption: their ratio says nothing; the table gives their absolute
//    excess);
//  - registration-bench-success.png: the success rate per family x method,
//    a heat table with the counts and the rate in each cell, and a row for
//    every family together.
// Values beyond an axis are drawn on its edge as hollow rings.
//
// Threads: [any]; allocates.
#pragma once

#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "regbench/runner.hpp"
#include "study/raster.hpp"

namespace vfix::regbench {

// The colour of a method in every figure (0xRRGGBB; a colour-blind safe
// palette, fixed per method so that figures of different runs compare).
uint32_t method_colour(Method m) noexcept;

study::RgbImage plot_in_region(std::span<const CaseResult> results, const BenchOptions& options);
study::RgbImage plot_outside(std::span<const CaseResult> results, const BenchOptions& options);
study::RgbImage plot_success(std::span<const CaseResult> results, const BenchOptions& options);

inline constexpr const char* kPlotFiles[] = {"registration-bench-in.png", "registration-bench-out.png",
                                             "registration-bench-success.png"};

// Creates `dir` if needed and writes the three figures there. False and a
// sentence naming the file in `error`; `written` gets the paths written.
bool write_plots(const std::filesystem::path& dir, std::span<const CaseResult> results, const BenchOptions& options,
                 std::string* error, std::vector<std::filesystem::path>* written = nullptr);

}  // namespace vfix::regbench
