// The live view (issue 11): what can be checked without a display. The window itself,
// drawn under Xvfb and read back, is tests/cli/live_view.sh (gtests run without a
// display server).
#include <cstdlib>
#include <optional>
#include <utility>
#include <vector>
#include <string>

#include <gtest/gtest.h>

#include "dofbox/sim_robot/robot_view_window.hpp"

using namespace dofbox;

namespace {

// Unsets DISPLAY / WAYLAND_DISPLAY for one test, as on a machine with no display.
class NoDisplay {
 public:
  NoDisplay() {
    for (const char* name : {"DISPLAY", "WAYLAND_DISPLAY"}) {
      const char* v = std::getenv(name);
      saved_.emplace_back(name, v != nullptr ? std::optional<std::string>(v) : std::nullopt);
      ::unsetenv(name);
    }
  }
  ~NoDisplay() {
    for (const auto& [name, value] : saved_) {
      if (value) ::setenv(name.c_str(), value->c_str(), 1);
    }
  }

 private:
  std::vector<std::pair<std::string, std::optional<std::string>>> saved_;
};

}  // namespace

TEST(RobotViewWindow, NoDisplayIsViewUnavailableInOneLine) {
  NoDisplay none;
  try {
    RobotViewWindow window;
    FAIL() << "a window opened without a display";
  } catch (const ViewUnavailable& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("no display"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
  // A second attempt fails the same way (GLFW was terminated cleanly, nothing leaked
  // into a half-open state).
  EXPECT_THROW(RobotViewWindow{}, ViewUnavailable);
}

TEST(RobotViewWindow, BadOptionsAreRangeErrors) {
  ViewOptions tiny;
  tiny.width = 8;
  EXPECT_THROW(RobotViewWindow{tiny}, RangeError);
  ViewOptions frozen;
  frozen.max_frames_per_s = 0.0;
  EXPECT_THROW(RobotViewWindow{frozen}, RangeError);
  ViewOptions shot;
  shot.screenshot_after_frames = -1;
  EXPECT_THROW(RobotViewWindow{shot}, RangeError);
}
