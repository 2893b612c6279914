#include "dofbox/lab/bench_connection.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <set>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dofbox/bus/bus_errors.hpp"
#include "dofbox/base/errors.hpp"

using namespace dofbox;
using ::testing::HasSubstr;

TEST(BenchConnection, SimulatedBenchIsAPseudoTerminalWithSixModules) {
  BenchConnection bench(BenchOptions{});
  EXPECT_TRUE(bench.simulated());
  EXPECT_THAT(bench.port(), HasSubstr("/dev/pts/"));
  EXPECT_EQ(bench.bench_name(), "simulated");
  EXPECT_EQ(bench.bus().scan().size(), 6u);
}

TEST(BenchConnection, SimulatedTimeAdvancesByTheWireTimeOfEachTransaction) {
  BenchConnection bench(BenchOptions{});
  const double t0 = bench.clock().now_s();
  for (int k = 0; k < 100; ++k) bench.bus().get_raw(0x10, "encoder_position");
  const double per_read_s = (bench.clock().now_s() - t0) / 100;
  // Checked dialect 2-byte read: 5 bytes out, 4 back at 115200 baud + 48 I2C bits at 100 kHz.
  const double expected_s = 9 * 10 / 115200.0 + 48 / 100000.0;
  EXPECT_NEAR(per_read_s, expected_s, 1e-9);
  // Waits of the program move the modules' time too.
  bench.clock().sleep_for(1.0);
  EXPECT_NEAR(static_cast<double>(bench.bus().get_raw(0x10, "tick_counter")),
              std::floor(bench.clock().now_s() * 264.0), 1.0);
}

TEST(BenchConnection, MissingPortIsAClearError) {
  BenchOptions options;
  options.port = "/dev/ttyUSB_nonexistent";
  try {
    BenchConnection bench(options);
    FAIL();
  } catch (const TransportError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/dev/ttyUSB_nonexistent"));
  }
}

TEST(BenchConnection, UnknownDialectIsRejected) {
  BenchOptions options;
  options.dialect = "morse";
  EXPECT_THROW(BenchConnection bench(options), Error);
}

// A child the toolkit starts (ffmpeg for the video, a plot script, the browser) must not
// inherit the bench's serial port, its pseudo-terminal, a pipe or a socket: it would keep
// the port busy after the program ended. A real child lists the descriptors it holds
// from /proc, once before the simulated bench (pty master, device host pipes, the serial
// port on the slave) is opened and once while it is open: the bench adds none.
namespace {

std::set<std::string> child_descriptors() {
  int out[2];
  if (::pipe2(out, O_CLOEXEC) != 0) return {"pipe2 failed"};
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, out[1], STDOUT_FILENO);
  const char* argv[] = {"/bin/sh", "-c", "ls -l /proc/$$/fd | awk '$9 > 2 { print $9, $11 }'", nullptr};
  pid_t child = -1;
  const int rc = ::posix_spawn(&child, "/bin/sh", &actions, nullptr, const_cast<char**>(argv), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(out[1]);
  std::string listing;
  char buffer[4096];
  for (ssize_t n; (n = ::read(out[0], buffer, sizeof buffer)) > 0;) listing.append(buffer, static_cast<std::size_t>(n));
  ::close(out[0]);
  if (rc != 0) return {"posix_spawn failed"};
  ::waitpid(child, nullptr, 0);
  std::set<std::string> held;
  std::istringstream lines(listing);
  for (std::string line; std::getline(lines, line);) held.insert(line);
  return held;
}

}  // namespace

TEST(BenchConnection, AChildStartedWhileTheBenchIsOpenHoldsNoPortPtyOrSocket) {
  const std::set<std::string> before = child_descriptors();  // what the test runner passes on
  BenchConnection bench(BenchOptions{});
  ASSERT_EQ(bench.bus().scan().size(), 6u);
  const std::set<std::string> during = child_descriptors();
  for (const std::string& held : during) {
    if (before.count(held) != 0) continue;
    EXPECT_THAT(held, ::testing::Not(HasSubstr("/dev/pts/")));
    EXPECT_THAT(held, ::testing::Not(HasSubstr("ptmx")));
    EXPECT_THAT(held, ::testing::Not(HasSubstr("socket:")));
    EXPECT_THAT(held, ::testing::Not(HasSubstr("pipe:")));
  }
  std::string listing;
  for (const std::string& held : during) listing += held + "; ";
  EXPECT_EQ(during.size(), before.size()) << "held while the bench is open: " << listing;
}
