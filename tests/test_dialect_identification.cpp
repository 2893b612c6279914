// identify_dialects on real pseudo-terminals: the simulated bench in each dialect
// (built in, and the docs' example file) is found and only in its own dialect, no
// module register is ever written, a peer that answers garbage is found in none and
// its bytes are kept, and a silent port is reported silent.
#include "dofbox/bus/dialect_identification.hpp"

#include <poll.h>
#include <unistd.h>

#include <atomic>
#include <thread>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dofbox/base/clock.hpp"
#include "dofbox/bus/translator_codec.hpp"
#include "dofbox/module/module_parameters.hpp"
#include "dofbox/sim/pseudo_terminal.hpp"
#include "dofbox/sim/pty_device_host.hpp"
#include "dofbox/sim/simulated_bench.hpp"

using namespace dofbox;
using ::testing::HasSubstr;

namespace {

/// The simulated bench, counting every register write that reaches a module.
class CountingTarget final : public I2cTarget {
 public:
  explicit CountingTarget(I2cTarget& inner) : inner_(inner) {}
  I2cStatus write(std::uint8_t address, std::uint8_t reg, std::span<const std::uint8_t> data) override {
    ++writes;
    return inner_.write(address, reg, data);
  }
  I2cStatus read(std::uint8_t address, std::uint8_t reg, std::span<std::uint8_t> data) override {
    return inner_.read(address, reg, data);
  }
  bool acknowledges(std::uint8_t address) override { return inner_.acknowledges(address); }
  std::atomic<int> writes{0};

 private:
  I2cTarget& inner_;
};

const std::string kExampleFile = std::string(DOFBOX_SOURCE_DIR) + "/docs/example-dialect.toml";

std::vector<std::string> all_dialects() { return {"checked", "usb-iss", "usb-i2c", kExampleFile}; }

IdentifyOptions quick() {
  IdentifyOptions o;
  o.timeout_ms = 150.0;
  return o;
}

const DialectTrial& trial_of(const std::vector<DialectTrial>& trials, const std::string& dialect) {
  for (const DialectTrial& t : trials) {
    if (t.dialect == dialect) return t;
  }
  throw std::runtime_error("no trial of " + dialect);
}

/// A peer on a pseudo-terminal that answers every burst of bytes with the same
/// garbage, as a box in an unknown framing (or at the wrong baud rate) would.
class GarbagePeer {
 public:
  GarbagePeer() : thread_([this] { serve(); }) {}
  ~GarbagePeer() {
    stop_ = true;
    thread_.join();
  }
  const std::string& port() const { return pty_.slave_path(); }

 private:
  void serve() {
    const std::uint8_t garbage[] = {'?', '?', 0xA5, 'E', 'R', 'R', '\r', '\n'};
    while (!stop_) {
      pollfd p{pty_.master_fd(), POLLIN, 0};
      if (::poll(&p, 1, 20) <= 0 || !(p.revents & POLLIN)) continue;
      std::uint8_t buffer[256];
      if (::read(pty_.master_fd(), buffer, sizeof buffer) <= 0) continue;
      (void)!::write(pty_.master_fd(), garbage, sizeof garbage);
    }
  }
  PseudoTerminal pty_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

class IdentifyOnSimulatedBench : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST_P(IdentifyOnSimulatedBench, FindsTheDialectOfTheBenchAndWritesNoModule) {
  const auto codec = make_codec(GetParam());
  SimulatedClock clock;
  SimulatedBench bench(nominal_module_parameters(), clock);
  CountingTarget counting(bench);
  PtyDeviceHostOptions host_options;
  host_options.simulated_clock = &clock;
  PtyDeviceHost host(*codec, counting, FaultPlan{}, host_options);

  const std::vector<DialectTrial> trials = identify_dialects(host.port(), all_dialects(), quick());
  ASSERT_EQ(trials.size(), 4u);
  for (const DialectTrial& t : trials) {
    if (t.dialect == GetParam()) {
      EXPECT_EQ(t.outcome, DialectTrial::Outcome::answered) << t.dialect << ": " << t.finding;
      EXPECT_EQ(t.modules.size(), 6u) << t.finding;
      EXPECT_THAT(t.finding, HasSubstr("6 DOF BOX modules found"));
      ASSERT_FALSE(t.exchanges.empty());
    } else {
      EXPECT_NE(t.outcome, DialectTrial::Outcome::answered)
          << t.dialect << " claimed a bench of " << GetParam() << ": " << t.finding;
    }
  }
  EXPECT_EQ(counting.writes.load(), 0) << "identify wrote to a module";
}

INSTANTIATE_TEST_SUITE_P(EveryDialect, IdentifyOnSimulatedBench, ::testing::ValuesIn(all_dialects()),
                         [](const ::testing::TestParamInfo<std::string>& p) { return "dialect" + std::to_string(p.index); });

TEST(IdentifyDialects, APeerAnsweringGarbageIsNoDialectAndItsBytesAreShown) {
  GarbagePeer peer;
  const std::vector<DialectTrial> trials = identify_dialects(peer.port(), all_dialects(), quick());
  for (const DialectTrial& t : trials) {
    EXPECT_EQ(t.outcome, DialectTrial::Outcome::garbled) << t.dialect << ": " << t.finding;
    bool received = false;
    for (const WireExchange& x : t.exchanges) received = received || !x.received.empty();
    EXPECT_TRUE(received) << t.dialect;
  }
  EXPECT_THAT(trial_of(trials, "usb-iss").finding, HasSubstr("not a USB-ISS"));
  EXPECT_THAT(trial_of(trials, "checked").finding, HasSubstr("not in this dialect"));
  EXPECT_EQ(trial_of(trials, "usb-iss").exchanges.front().received.front(), '?');
}

TEST(IdentifyDialects, ASilentPortIsSilentInEveryDialect) {
  PseudoTerminal pty;  // nobody reads or answers the master side
  const std::vector<DialectTrial> trials = identify_dialects(pty.slave_path(), all_dialects(), quick());
  for (const DialectTrial& t : trials) {
    EXPECT_EQ(t.outcome, DialectTrial::Outcome::silent) << t.dialect << ": " << t.finding;
  }
  EXPECT_THAT(trial_of(trials, "checked").finding, HasSubstr("no answer to a read of device_id"));
}
