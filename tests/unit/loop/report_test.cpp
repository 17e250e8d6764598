#include "loop/report.hpp"

#include <gtest/gtest.h>

#include <string>

#include "core/json_writer.hpp"

namespace {

using vfix::LoopReport;

LoopReport sample() {
  LoopReport r;
  r.ticks = 1000;
  r.elapsed_s = 1.0012;
  r.target_rate_hz = 1000;
  r.achieved_rate_hz = 999.5;
  r.stop_reason = vfix::StopReason::tick_limit;
  r.read = {1000, 1e-6, 2e-6, 2e-6, 5e-6, 9e-6, 12e-6};
  r.evaluate = {1000, 10e-6, 20e-6, 19e-6, 40e-6, 80e-6, 95e-6};
  r.write = {1000, 1e-6, 1.5e-6, 1.4e-6, 3e-6, 6e-6, 7e-6};
  r.compute = {1000, 12e-6, 23.5e-6, 22e-6, 48e-6, 90e-6, 110e-6};
  r.jitter = {1000, 0.1e-6, 3e-6, 2e-6, 20e-6, 60e-6, 80e-6};
  r.deadline_misses = 2;
  r.skipped_deadlines = 3;
  r.compute_histogram = {{12e-6, 13e-6, 100}, {20e-6, 21e-6, 800}, {100e-6, 110e-6, 100}};
  r.realtime_notes = {"SCHED_FIFO priority 80: refused: Operation not permitted"};
  r.rt_guard = {true, true, true, 0, 0, 0, 0};
  return r;
}

TEST(LoopReport, TextHasTheSummaryPhasesHistogramAndNotes) {
  const std::string text = vfix::format_report_text(sample());
  EXPECT_NE(text.find("1000 ticks in 1.001 s, target 1000.0 Hz, achieved 999.5 Hz"), std::string::npos) << text;
  EXPECT_NE(text.find("stopped by: tick-limit"), std::string::npos);
  EXPECT_NE(text.find("deadline misses: 2 (deadlines skipped by re-phasing: 3)"), std::string::npos);
  // Aligned columns in microseconds: mean, min, p50, p99, p99.9, max.
  EXPECT_NE(text.find("  evaluate          20.00      10.00      19.00      40.00      80.00      95.00"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("compute time:"), std::string::npos);
  EXPECT_NE(text.find("#"), std::string::npos) << "an ASCII histogram";
  EXPECT_NE(text.find("80.0%"), std::string::npos) << "the 800-tick row's share" << text;
  EXPECT_NE(text.find("SCHED_FIFO priority 80: refused: Operation not permitted"), std::string::npos);
  EXPECT_NE(text.find("allocations 0, frees 0, locks 0, throws 0"), std::string::npos) << text;
}

TEST(LoopReport, TextSaysWhenCountingIsUnavailable) {
  LoopReport r = sample();
  r.rt_guard = {};
  EXPECT_NE(vfix::format_report_text(r).find("allocation counting unavailable"), std::string::npos);
  r.rt_guard = {true, false, false, 3, 3, 0, 0};
  const std::string text = vfix::format_report_text(r);
  EXPECT_NE(text.find("allocations 3, frees 3, locks not counted in this build"), std::string::npos) << text;
}

TEST(LoopReport, TextForFreeRunAndEmptyRuns) {
  LoopReport r = sample();
  r.free_run = true;
  r.target_rate_hz = 0;
  r.jitter = {};
  std::string text = vfix::format_report_text(r);
  EXPECT_NE(text.find("free run, 1000 ticks"), std::string::npos) << text;
  EXPECT_EQ(text.find("deadline misses"), std::string::npos);
  r = LoopReport{};
  text = vfix::format_report_text(r);
  EXPECT_NE(text.find("(no ticks)"), std::string::npos) << text;
}

TEST(LoopReport, JsonHasEveryField) {
  vfix::JsonWriter json(0);
  vfix::write_report_json(json, sample());
  const std::string& s = json.str();
  for (const char* want :
       {"{\"ticks\":1000,", "\"elapsed_s\":1.0012", "\"free_run\":false", "\"target_rate_hz\":1000",
        "\"achieved_rate_hz\":999.5", "\"stop_reason\":\"tick-limit\"", "\"deadline_misses\":2",
        "\"skipped_deadlines\":3", "\"phases\":{\"read\":{\"count\":1000,", "\"evaluate\":{", "\"write\":{",
        "\"compute\":{", "\"jitter\":{", "\"p999_s\":", "\"p50_s\":", "\"max_s\":",
        "\"compute_histogram\":[{\"lower_s\":1.2e-05,\"upper_s\":1.3e-05,\"count\":100}",
        "\"realtime_notes\":[\"SCHED_FIFO priority 80: refused: Operation not permitted\"]",
        "\"rt_guard\":{\"available\":true,\"locks_counted\":true,\"throws_counted\":true,\"allocations\":0,"})
    EXPECT_NE(s.find(want), std::string::npos) << "missing " << want << " in " << s;
  EXPECT_EQ(s.back(), '}');
}

}  // namespace
