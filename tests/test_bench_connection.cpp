#include "dofbox/lab/bench_connection.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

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
// inherit the bench's serial port, its pseudo-terminal or a socket: it would keep the
// port busy after the program ended. A real child, spawned while the simulated bench
// (pty master, device host pipes, the serial port on the slave) is open, lists the
// descriptors it holds from /proc.
TEST(BenchConnection, AChildStartedWhileTheBenchIsOpenHoldsNoPortPtyOrSocket) {
  BenchConnection bench(BenchOptions{});
  ASSERT_EQ(bench.bus().scan().size(), 6u);
  int out[2];
  ASSERT_EQ(::pipe2(out, O_CLOEXEC), 0);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, out[1], STDOUT_FILENO);
  const char* argv[] = {"/bin/sh", "-c", "for f in /proc/$$/fd/*; do echo \"${f##*/} $(readlink \"$f\")\"; done",
                        nullptr};
  pid_t child = -1;
  ASSERT_EQ(::posix_spawn(&child, "/bin/sh", &actions, nullptr, const_cast<char**>(argv), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  ::close(out[1]);
  std::string listing;
  char buffer[4096];
  for (ssize_t n; (n = ::read(out[0], buffer, sizeof buffer)) > 0;) listing.append(buffer, static_cast<std::size_t>(n));
  ::close(out[0]);
  int status = 0;
  ::waitpid(child, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << listing;
  std::istringstream lines(listing);
  int inherited = 0;
  for (std::string line; std::getline(lines, line);) {
    std::istringstream words(line);
    int fd = -1;
    std::string target;
    words >> fd >> target;
    if (fd <= 2) continue;  // its own stdin, stdout, stderr
    ++inherited;
    EXPECT_THAT(target, ::testing::Not(HasSubstr("/dev/pts/"))) << "fd " << fd;
    EXPECT_THAT(target, ::testing::Not(HasSubstr("ptmx"))) << "fd " << fd;
    EXPECT_THAT(target, ::testing::Not(HasSubstr("socket:"))) << "fd " << fd;
    EXPECT_THAT(target, ::testing::Not(HasSubstr(bench.port()))) << "fd " << fd;
  }
  // The shell's own descriptor of the directory it lists is the only one expected.
  EXPECT_LE(inherited, 1) << listing;
}
