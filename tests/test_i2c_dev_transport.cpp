// The Linux i2c-dev transport (issue 16): ModuleBus over /dev/i2c-N. The kernel's
// ioctls are stood in for by an I2cDevSystem whose I2C_RDWR runs the messages on the
// simulated modules (the seam fmt's tests use for POSIX calls), plus the real ioctl
// path when this machine has a /dev/i2c-*.
#include "dofbox/bus/i2c_dev_transport.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <map>

#include <fcntl.h>
#include <linux/i2c-dev.h>
#include <linux/i2c.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dofbox/bus/bus_errors.hpp"
#include "dofbox/bus/module_bus.hpp"
#include "dofbox/bus/translator_client.hpp"
#include "dofbox/module/register_map.hpp"
#include "dofbox/sim/simulated_bench.hpp"

using namespace dofbox;
using ::testing::HasSubstr;

namespace {

/// A kernel I2C bus with the simulated modules on it, as seen through i2c-dev.
class FakeI2cBus final : public I2cDevSystem {
 public:
  explicit FakeI2cBus(I2cTarget& target) : target_(target) {}

  int open(const char* path, int) override {
    if (std::string(path) != "/dev/i2c-7") {
      errno = ENOENT;
      return -1;
    }
    return kFd;
  }
  int close(int) override {
    ++closes;
    return 0;
  }
  int ioctl(int fd, unsigned long request, unsigned long arg) override {
    if (fd != kFd) {
      errno = EBADF;
      return -1;
    }
    switch (request) {
      case I2C_FUNCS:
        *reinterpret_cast<unsigned long*>(arg) = funcs;
        return 0;
      case I2C_TIMEOUT:
        timeout_ticks = arg;
        return 0;
      case I2C_RETRIES:
        retries = arg;
        return 0;
      case I2C_RDWR:
        return rdwr(*reinterpret_cast<i2c_rdwr_ioctl_data*>(arg));
      default:
        errno = ENOTTY;
        return -1;
    }
  }

  unsigned long funcs{I2C_FUNC_I2C | I2C_FUNC_SMBUS_EMUL};
  unsigned long timeout_ticks{};
  unsigned long retries{99};
  int closes{};
  std::size_t rdwr_calls{};
  std::vector<std::size_t> messages_per_call;
  std::map<std::size_t, int> fail_call_with;  ///< call number (1-based) -> errno

 private:
  int rdwr(const i2c_rdwr_ioctl_data& t) {
    ++rdwr_calls;
    messages_per_call.push_back(t.nmsgs);
    if (auto it = fail_call_with.find(rdwr_calls); it != fail_call_with.end()) {
      errno = it->second;
      return -1;
    }
    const i2c_msg& first = t.msgs[0];
    const auto address = static_cast<std::uint8_t>(first.addr);
    if (!target_.acknowledges(address)) {
      errno = ENXIO;  // fault-codes.rst: the address phase got no ACK
      return -1;
    }
    if (t.nmsgs == 1 && (first.flags & I2C_M_RD) == 0) {
      const std::span<const std::uint8_t> data(first.buf + 1, first.len - 1u);
      if (target_.write(address, first.buf[0], data) != I2cStatus::ack) {
        errno = EREMOTEIO;
        return -1;
      }
      return 1;
    }
    if (t.nmsgs == 2 && first.len == 1 && (t.msgs[1].flags & I2C_M_RD) != 0 && t.msgs[1].addr == first.addr) {
      if (target_.read(address, first.buf[0], std::span(t.msgs[1].buf, t.msgs[1].len)) != I2cStatus::ack) {
        errno = EREMOTEIO;
        return -1;
      }
      return 2;
    }
    errno = EINVAL;
    return -1;
  }
  static constexpr int kFd = 42;
  I2cTarget& target_;
};

struct OnI2cDev {
  explicit OnI2cDev(TranslatorClientOptions o = quick()) : fake(bench), transport("/dev/i2c-7", options()),
                                                             client(transport, I2cDevTransport::codec(), o), bus(client) {}
  I2cDevOptions options() {
    I2cDevOptions o;
    o.system = &fake;
    o.timeout_ms = 50.0;
    return o;
  }
  static TranslatorClientOptions quick() {
    TranslatorClientOptions o;
    o.timeout_ms = 20.0;
    return o;
  }
  SimulatedClock clock;
  SimulatedBench bench{nominal_module_parameters(), clock};
  FakeI2cBus fake;
  I2cDevTransport transport;
  TranslatorClient client;
  ModuleBus bus;
};

}  // namespace

TEST(I2cDevTransport, PortNames) {
  EXPECT_TRUE(is_i2c_dev_port("/dev/i2c-1"));
  EXPECT_TRUE(is_i2c_dev_port("/dev/i2c/0"));
  EXPECT_FALSE(is_i2c_dev_port("/dev/ttyUSB0"));
  EXPECT_FALSE(is_i2c_dev_port("i2c-1"));
}

TEST(I2cDevTransport, OpenSetsTheKernelTimeoutAndNoKernelRetries) {
  OnI2cDev f;
  EXPECT_EQ(f.fake.timeout_ticks, 5u);  // 50 ms in 10 ms units
  EXPECT_EQ(f.fake.retries, 0u);        // the client retries
}

TEST(I2cDevTransport, ScanFindsTheSixModulesOneTransferPerAddress) {
  OnI2cDev f;
  EXPECT_EQ(f.bus.scan(), (std::vector<std::uint8_t>{0x10, 0x11, 0x12, 0x13, 0x14, 0x15}));
  EXPECT_EQ(f.fake.rdwr_calls, 112u);  // 0x08..0x77, absent ones refused with ENXIO
  EXPECT_EQ(f.client.stats().timeouts, 0u);
}

TEST(I2cDevTransport, RegisterReadIsOneCombinedWriteThenReadTransfer) {
  OnI2cDev f;
  f.bus.set_raw(0x11, "position_setpoint", -171);
  EXPECT_EQ(f.bus.get_raw(0x11, "position_setpoint"), -171);
  EXPECT_EQ(f.fake.messages_per_call, (std::vector<std::size_t>{1, 2}));  // write: 1 message; read: 2 in one ioctl
  EXPECT_EQ(f.bus.get_raw(0x11, "device_id"), 0xDB);
}

TEST(I2cDevTransport, BatchedCyclesRunFrameByFrameInOrder) {
  OnI2cDev f;
  const RegisterMap& map = f.bus.map();
  const RegisterInfo* sp = &map.at("position_setpoint");
  std::vector<CycleWrite> writes;
  std::vector<CycleRead> reads;
  for (std::uint8_t a = 0x10; a < 0x16; ++a) {
    writes.push_back({a, sp, 100 + a});
    reads.push_back({a, sp});
  }
  const auto values = f.bus.cycle(writes, reads);
  ASSERT_EQ(values.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(values[i], 100 + 0x10 + static_cast<int>(i));
  EXPECT_EQ(f.transport.transfers(), 12u);
  // Pipelined cycles too (two in flight).
  f.bus.submit_cycle(writes, reads);
  f.bus.submit_cycle(writes, reads);
  EXPECT_EQ(f.bus.complete_cycle().values.size(), 6u);
  EXPECT_EQ(f.bus.complete_cycle().values.size(), 6u);
}

TEST(I2cDevTransport, AbsentAndRefusedBecomeNackErrors) {
  OnI2cDev f;
  try {
    f.bus.get_raw(0x30, "device_id");
    FAIL() << "no throw";
  } catch (const NackError& e) {
    EXPECT_TRUE(e.absent());
    EXPECT_THAT(e.what(), HasSubstr("/dev/i2c-7: module 0x30"));
  }
  f.fake.fail_call_with[f.fake.rdwr_calls + 1] = EREMOTEIO;
  try {
    f.bus.get_raw(0x10, "device_id");
    FAIL() << "no throw";
  } catch (const NackError& e) {
    EXPECT_FALSE(e.absent());
  }
}

TEST(I2cDevTransport, AKernelTimeoutIsRetriedAndAnUnpluggedAdapterIsAHangup) {
  OnI2cDev f;
  f.fake.fail_call_with[1] = ETIMEDOUT;
  EXPECT_EQ(f.bus.get_raw(0x12, "device_id"), 0xDB);
  EXPECT_EQ(f.client.stats().timeouts, 1u);
  EXPECT_EQ(f.transport.last_errno(), ETIMEDOUT);
  f.fake.fail_call_with[f.fake.rdwr_calls + 1] = ETIMEDOUT;
  f.fake.fail_call_with[f.fake.rdwr_calls + 2] = ETIMEDOUT;
  f.fake.fail_call_with[f.fake.rdwr_calls + 3] = ETIMEDOUT;
  EXPECT_THROW(f.bus.get_raw(0x12, "device_id"), TimeoutError);  // 1 + 2 retries
  f.fake.fail_call_with[f.fake.rdwr_calls + 1] = ENODEV;
  EXPECT_THROW(f.bus.get_raw(0x12, "device_id"), HangupError);
}

TEST(I2cDevTransport, OpenFailuresSayWhatToDo) {
  SimulatedClock clock;
  SimulatedBench bench{nominal_module_parameters(), clock};
  FakeI2cBus fake(bench);
  I2cDevOptions o;
  o.system = &fake;
  try {
    I2cDevTransport t("/dev/i2c-3", o);
    FAIL() << "no throw";
  } catch (const TransportError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/dev/i2c-3: no such I2C bus"));
  }
  fake.funcs = I2C_FUNC_SMBUS_BYTE_DATA;
  try {
    I2cDevTransport t("/dev/i2c-7", o);
    FAIL() << "no throw";
  } catch (const TransportError& e) {
    EXPECT_THAT(e.what(), HasSubstr("SMBus only"));
  }
  EXPECT_EQ(fake.closes, 1);
}

TEST(I2cDevTransport, TheRealIoctlPath) {
  std::string bus;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator("/dev", ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("i2c-", 0) == 0) {
      bus = entry.path().string();
      break;
    }
  }
  if (bus.empty()) {
    GTEST_SKIP() << "no /dev/i2c-* on this machine (load i2c-dev with an adapter, or i2c-stub, to run the "
                    "real ioctl path)";
  }
  try {
    I2cDevTransport transport(bus);
    TranslatorClient client(transport, I2cDevTransport::codec());
    ModuleBus modules(client);
    const auto found = modules.scan();  // whatever is on it: the ioctls must go through
    RecordProperty("modules_found", static_cast<int>(found.size()));
    // What answered is a set of valid 7-bit addresses, the same on a second scan, and a
    // module found there answers a register read with a mode the firmware knows.
    for (std::size_t i = 0; i < found.size(); ++i) {
      EXPECT_GE(found[i], 0x08) << "reserved address answered";
      EXPECT_LE(found[i], 0x77) << "reserved address answered";
      if (i > 0) EXPECT_LT(found[i - 1], found[i]) << "scan order or duplicate";
    }
    EXPECT_EQ(modules.scan(), found) << "a second scan of " << bus << " found other devices";
    if (!found.empty()) {
      const auto mode = modules.get_raw(found.front(), "mode");
      EXPECT_GE(mode, 0);
      EXPECT_LE(mode, static_cast<std::int64_t>(ControlMode::position));
    }
  } catch (const TransportError& e) {
    // A bus we may not open (permissions) or an SMBus-only adapter is a refusal with
    // advice, not a crash; say so and skip.
    GTEST_SKIP() << bus << " could not be used: " << e.what();
  }
}
