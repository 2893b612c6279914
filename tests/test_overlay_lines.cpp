#include "dofbox/sim_robot/overlay_lines.hpp"

#include <gtest/gtest.h>

using namespace dofbox;

TEST(OverlayLines, AKeyKeepsItsPlaceAndTakesTheNewestText) {
  OverlayLines lines;
  lines.set("command", "forwards");
  lines.set("payload", "0.5 kg");
  lines.set("command", "stop");
  lines.set("note", "");
  std::string left = "time";
  std::string right = "1.00 s";
  lines.append_to(left, right);
  EXPECT_EQ(lines.size(), 3u);
  EXPECT_EQ(left, "time\ncommand\npayload\nnote");
  EXPECT_EQ(right, "1.00 s\nstop\n0.5 kg\n-") << "an empty text shows as '-'";
}

TEST(OverlayLines, NoLinesAppendNothing) {
  const OverlayLines lines;
  std::string left = "a";
  std::string right = "b";
  lines.append_to(left, right);
  EXPECT_EQ(left, "a");
  EXPECT_EQ(right, "b");
}
