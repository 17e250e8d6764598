// The links half of the run report: vfix's own rejects by reason, and the
// kernel's drops beside them (ABI 2.1), or that a plugin does not count
// them; text and JSON.
#include "cli/link_report.hpp"

#include <gtest/gtest.h>

#include <string>

namespace vfix::cli {
namespace {

DeviceLink link(uint64_t kernel_dropped) {
  DeviceLink l;
  l.role = "master";
  l.plugin = "dvrk_mtm";
  l.stats.struct_size = sizeof l.stats;
  l.stats.received = 15012;
  l.stats.sent = 1013;
  l.stats.rejected[VFIX_REJECT_FOREIGN_SENDER] = 149461;
  l.stats.rejected[VFIX_REJECT_VALUE] = 20;
  l.stats.kernel_dropped = kernel_dropped;
  return l;
}

TEST(LinkReport, TheKernelsDropsStandBesideTheRejects) {
  const std::string text = format_links_text({link(104317)});
  EXPECT_NE(text.find("link master (dvrk_mtm)  15012 received, 1013 sent"), std::string::npos) << text;
  EXPECT_NE(text.find("149481 rejected (149461 foreign sender, 20 bad value), 104317 dropped by the "
                      "kernel, 0 silent trips, 0 fallbacks"),
            std::string::npos)
      << text;
  JsonWriter w(0);
  write_links_json(w, {link(104317)});
  const std::string json = w.str();
  EXPECT_NE(json.find("\"foreign_sender\":149461"), std::string::npos) << json;
  EXPECT_NE(json.find("\"kernel_dropped\":104317"), std::string::npos) << json;
}

TEST(LinkReport, APluginThatDoesNotCountThemSaysSo) {
  const std::string text = format_links_text({link(VFIX_LINK_NOT_COUNTED)});
  EXPECT_NE(text.find("kernel drops not counted"), std::string::npos) << text;
  JsonWriter w(0);
  write_links_json(w, {link(VFIX_LINK_NOT_COUNTED)});
  EXPECT_NE(w.str().find("\"kernel_dropped\":null"), std::string::npos) << w.str();
}

}  // namespace
}  // namespace vfix::cli
