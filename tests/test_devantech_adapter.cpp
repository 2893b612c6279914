// The Devantech USB-ISS and USB-I2C dialects (issue 16): the bytes the toolkit sends
// against the examples of Devantech's pages, the emulator's answer to each command,
// the open-time check refusing the wrong adapter, and the scan with and without
// I2C_TEST. Page quotes: libdofbox/bus/src/devantech_adapter.cpp, docs/protocol.md.
#include "dofbox/bus/devantech_adapter.hpp"

#include <deque>

#include <termios.h>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dofbox/base/errors.hpp"
#include "dofbox/bus/bus_errors.hpp"
#include "dofbox/bus/module_bus.hpp"
#include "dofbox/bus/translator_client.hpp"
#include "dofbox/bus/translator_codec.hpp"
#include "dofbox/module/register_map.hpp"
#include "dofbox/bus/serial_transport.hpp"
#include "dofbox/sim/pseudo_terminal.hpp"
#include "dofbox/sim/simulated_bench.hpp"
#include "dofbox/sim/translator_device.hpp"

using namespace dofbox;
using ::testing::HasSubstr;
using Bytes = std::vector<std::uint8_t>;

namespace {

/// The line to an emulated adapter, recording every byte the PC sends.
class RecordingTransport final : public Transport {
 public:
  explicit RecordingTransport(Transport& inner) : inner_(inner) {}
  void write(std::span<const std::uint8_t> bytes) override {
    sent.insert(sent.end(), bytes.begin(), bytes.end());
    inner_.write(bytes);
  }
  std::size_t read_some(std::span<std::uint8_t> buffer, double timeout_ms) override {
    return inner_.read_some(buffer, timeout_ms);
  }
  void discard_input() override { inner_.discard_input(); }
  const std::string& name() const override { return inner_.name(); }
  Bytes sent;

 private:
  Transport& inner_;
};

/// Six simulated modules behind an emulated adapter of `dialect`, in process.
struct Emulated {
  explicit Emulated(const std::string& dialect, int firmware = -1)
      : codec(make_codec(dialect)),
        translator("inproc:" + dialect, *codec, bench, FaultPlan{}, options(firmware)),
        line(translator.transport()) {}
  static TranslatorDeviceOptions options(int firmware) {
    TranslatorDeviceOptions o;
    o.adapter.firmware = firmware;
    return o;
  }
  SimulatedClock clock;
  SimulatedBench bench{nominal_module_parameters(), clock};
  std::unique_ptr<TranslatorCodec> codec;
  InProcessTranslator translator;
  RecordingTransport line;
};

AdapterOpenOptions quick() {
  AdapterOpenOptions o;
  o.timeout_ms = 60.0;
  return o;
}

/// The emulator's answer to one command, fed straight to the device.
Bytes answer(TranslatorDevice& device, Bytes command) { return device.feed_bytes(command); }

std::uint8_t reg(std::string_view name) { return RegisterMap::shipped().at(name).address; }

}  // namespace

// ---------------------------------------------------------------- codecs

TEST(DevantechDialects, NamesSerialSettingsAndTheDevantechAlias) {
  EXPECT_EQ(make_codec("usb-iss")->name(), "usb-iss");
  EXPECT_EQ(make_codec("devantech")->name(), "usb-iss");  // the alias (issue 16)
  EXPECT_EQ(make_codec("usb-i2c")->name(), "usb-i2c");
  // usb_i2c_tech.htm: "19200 baud, 8 data bits, no parity and two stop bits".
  EXPECT_EQ(make_codec("usb-i2c")->serial_format(), (SerialFormat{19200, 2}));
  // usb_iss_tech.htm: the COM port settings "are not actually used".
  EXPECT_EQ(make_codec("usb-iss")->serial_format(), (SerialFormat{115200, 1}));
  EXPECT_FALSE(make_codec("usb-iss")->detects_corruption());
  try {
    make_codec("usb-isp");
    FAIL() << "no throw";
  } catch (const RangeError& e) {
    EXPECT_THAT(e.what(), HasSubstr("usb-iss, usb-i2c"));
  }
}

TEST(DevantechDialects, TheUsbI2cPortIsOpenedAt19200With2StopBits) {
  PseudoTerminal pty;
  const SerialFormat f = make_codec("usb-i2c")->serial_format();
  SerialOptions o;
  o.baud_rate = f.baud;
  o.stop_bits = f.stop_bits;
  SerialTransport port(pty.slave_path(), o);
  termios tio{};
  ASSERT_EQ(::tcgetattr(pty.master_fd(), &tio), 0);  // the pty pair shares one termios
  EXPECT_NE(tio.c_cflag & CSTOPB, 0u);
  EXPECT_EQ(::cfgetospeed(&tio), static_cast<speed_t>(B19200));
}

TEST(DevantechDialects, I2cAd1FramesAreThoseOfTheSpecificationExamples) {
  const auto codec = make_codec("usb-iss");
  // usb_iss_i2c_tech.htm: "0x55 0xE0 0x00 0x01 0x51" starts an SRF08 at 0xE0 ranging.
  const Bytes srf08{0x51};
  EXPECT_EQ(codec->encode_request(I2cRequest::write(0xE0 >> 1, 0x00, srf08)), (Bytes{0x55, 0xE0, 0x00, 0x01, 0x51}));
  // "an 8 byte sequence to initialize the MD22 motor driver": 55 B0 00 04 01 00 00 02.
  const Bytes md22{0x01, 0x00, 0x00, 0x02};
  EXPECT_EQ(codec->encode_request(I2cRequest::write(0xB0 >> 1, 0x00, md22)),
            (Bytes{0x55, 0xB0, 0x00, 0x04, 0x01, 0x00, 0x00, 0x02}));
  // "reading the two byte bearing from the CMPS03": 55 C1 02 02, two bytes back.
  const auto bearing = I2cRequest::read(0xC0 >> 1, 0x02, 2);
  EXPECT_EQ(codec->encode_request(bearing), (Bytes{0x55, 0xC1, 0x02, 0x02}));
  EXPECT_EQ(codec->reply_size(bearing), 2u);
  // "0x00 (zero) if the write command failed and non-zero if the write succeeded".
  const auto w = I2cRequest::write(0x70, 0, srf08);
  EXPECT_EQ(codec->decode_reply(w, Bytes{0x00}).status, I2cStatus::nack);
  EXPECT_EQ(codec->decode_reply(w, Bytes{0x2A}).status, I2cStatus::ack);
  // I2C_TEST: "0x58 0xA0" tests the device at 8-bit address 0xA0.
  EXPECT_EQ(codec->encode_probe(0xA0 >> 1), (Bytes{0x58, 0xA0}));
  EXPECT_TRUE(codec->decode_probe(0x50, Bytes{0x01}));
  EXPECT_FALSE(codec->decode_probe(0x50, Bytes{0x00}));
  EXPECT_FALSE(make_codec("usb-i2c")->has_probe());
}

TEST(DevantechDialects, IssModeCommandsAndClocks) {
  // usb_iss_tech.htm, "I2C Modes": "0x5A 0x02 0x60 0x04 ... will initialize I2C to
  // 100khz using the hardware I2C peripheral".
  EXPECT_EQ(iss_mode_command(0x60, 0x04), (Bytes{0x5A, 0x02, 0x60, 0x04}));
  // The toolkit's own: I/O1 and I/O2 as digital inputs (10 10).
  EXPECT_EQ(iss_mode_command(iss_i2c_mode(100e3)), (Bytes{0x5A, 0x02, 0x60, 0x0A}));
  EXPECT_EQ(iss_i2c_mode(400e3), 0x70);
  EXPECT_EQ(iss_i2c_mode(1000e3), 0x80);
  EXPECT_EQ(iss_i2c_mode(50e3), 0x30);
  EXPECT_EQ(iss_i2c_mode(20e3), 0x20);
  EXPECT_THROW(iss_i2c_mode(123e3), RangeError);
  EXPECT_EQ(iss_mode_name(0x40), "100 kHz software I2C");
  EXPECT_EQ(iss_mode_name(0x71), "400 kHz hardware I2C + serial");
}

// ---------------------------------------------------------------- the emulator

TEST(DevantechEmulator, UsbIssSetupCommandsAnswerAsTheSpecificationSays) {
  Emulated e("usb-iss", /*firmware=*/2);
  TranslatorDevice& d = e.translator.device();
  // "Send 0x5A, 0x01. Receive 0x07, 0x02, 0x40." (firmware 2, power-up mode 0x40)
  EXPECT_EQ(answer(d, {0x5A, 0x01}), (Bytes{0x07, 0x02, 0x40}));
  // "Send 0x5A, 0x03. Receive 0x30, ..., 0x31. (that's "00000001")"
  EXPECT_EQ(answer(d, {0x5A, 0x03}), (Bytes{0x30, 0x30, 0x30, 0x30, 0x30, 0x30, 0x30, 0x31}));
  // ISS_MODE: "Under normal circumstances the response will be 0xFF, 0x00".
  EXPECT_EQ(answer(d, {0x5A, 0x02, 0x60, 0x04}), (Bytes{0xFF, 0x00}));
  EXPECT_EQ(answer(d, {0x5A, 0x01}), (Bytes{0x07, 0x02, 0x60}));
  // An unknown mode: NACK, "0x05 Unknown Command".
  EXPECT_EQ(answer(d, {0x5A, 0x02, 0x33, 0x00}), (Bytes{0x00, 0x05}));
  EXPECT_EQ(answer(d, {0x5A, 0x01}), (Bytes{0x07, 0x02, 0x60}));
  // I2C + serial is 5 bytes ("0x5A 0x02 0x71 0x00 0x9B"), I/O + serial 6.
  EXPECT_EQ(answer(d, {0x5A, 0x02, 0x71, 0x00, 0x9B}), (Bytes{0xFF, 0x00}));
  EXPECT_EQ(answer(d, {0x5A, 0x02, 0x01, 0x00, 0x9B, 0xB0}), (Bytes{0xFF, 0x00}));
  EXPECT_EQ(answer(d, {0x5A, 0x01}), (Bytes{0x07, 0x02, 0x01}));
  // A sub-command the page does not list: dropped, no answer.
  EXPECT_EQ(answer(d, {0x5A, 0x07}), Bytes{});
}

TEST(DevantechEmulator, UsbIssI2cCommandsBeforeAndAfterIssMode) {
  Emulated e("usb-iss");
  TranslatorDevice& d = e.translator.device();
  const std::uint8_t id = reg("device_id");
  // Power-up mode 0x40 is an I2C mode: I2C commands work before any ISS_MODE.
  EXPECT_EQ(answer(d, {0x55, 0x21, id, 0x01}), (Bytes{0xDB}));  // module 0x10's device id
  EXPECT_EQ(answer(d, {0x55, 0xA1, id, 0x01}), (Bytes{0xFF}));  // 0x50: nobody, "0xFF's"
  // I2C_TEST: "zero if no device is detected or non-zero if the device was detected".
  EXPECT_EQ(answer(d, {0x58, 0x20}), (Bytes{0x01}));
  EXPECT_EQ(answer(d, {0x58, 0xA0}), (Bytes{0x00}));
  // I2C_SGL write sets module 0x11's register pointer, I2C_SGL read reads there.
  EXPECT_EQ(answer(d, {0x53, 0x22, id}), (Bytes{0x01}));
  EXPECT_EQ(answer(d, {0x53, 0x23}), (Bytes{0xDB}));
  EXPECT_EQ(answer(d, {0x53, 0xA0, 0x00}), (Bytes{0x00}));  // absent: "0x00 (zero) if the write command failed"
  // I2C_AD0 reads on from where the last access ended; a 2-byte I2C_AD0 write is a
  // register write (first byte the register).
  const std::uint8_t sp = reg("position_setpoint");
  EXPECT_EQ(answer(d, {0x55, 0x20, sp, 0x02, 0x01, 0x00}), (Bytes{0x01}));        // 256 counts
  EXPECT_EQ(answer(d, {0x55, 0x20, sp, 0x02, 0x04, 0x00}), (Bytes{0x00}));        // 1024: beyond +/-768, refused
  EXPECT_EQ(answer(d, {0x54, 0x20, 0x03, sp, 0x00, 0x40}), (Bytes{0x01}));        // 64 counts
  EXPECT_EQ(answer(d, {0x55, 0x21, sp, 0x02}), (Bytes{0x00, 0x40}));
  EXPECT_EQ(answer(d, {0x53, 0x20, sp}), (Bytes{0x01}));
  EXPECT_EQ(answer(d, {0x54, 0x21, 0x02}), (Bytes{0x00, 0x40}));
  // A non-I2C mode (I/O): nothing reaches the bus - writes 00, reads FF, I2C_TEST 00.
  EXPECT_EQ(answer(d, {0x5A, 0x02, 0x00, 0xAA}), (Bytes{0xFF, 0x00}));
  EXPECT_EQ(answer(d, {0x55, 0x21, id, 0x01}), (Bytes{0xFF}));
  EXPECT_EQ(answer(d, {0x55, 0x20, sp, 0x02, 0x00, 0x00}), (Bytes{0x00}));
  EXPECT_EQ(answer(d, {0x58, 0x20}), (Bytes{0x00}));
  // Back to I2C: the setpoint written before the I/O mode is still there.
  EXPECT_EQ(answer(d, {0x5A, 0x02, 0x60, 0x0A}), (Bytes{0xFF, 0x00}));
  EXPECT_EQ(answer(d, {0x55, 0x21, sp, 0x02}), (Bytes{0x00, 0x40}));
}

TEST(DevantechEmulator, FirmwareBeforeFiveHasNoI2cTest) {
  Emulated e("usb-iss", /*firmware=*/4);
  TranslatorDevice& d = e.translator.device();
  EXPECT_EQ(answer(d, {0x5A, 0x01}), (Bytes{0x07, 0x04, 0x40}));
  EXPECT_EQ(answer(d, {0x58, 0x20}), Bytes{});  // "(V5 or later firmware only)"
}

TEST(DevantechEmulator, UsbI2cCommands) {
  Emulated e("usb-i2c");
  TranslatorDevice& d = e.translator.device();
  EXPECT_EQ(answer(d, {0x5A, 0x01, 0x00, 0x00}), (Bytes{0x06}));  // revision
  // "0x5A 0x10 0x0E 0x00(unused)": red LED off, I/O lines high; the pin byte comes back.
  EXPECT_EQ(answer(d, {0x5A, 0x10, 0x0E, 0x00}), (Bytes{0x0E}));
  EXPECT_EQ(answer(d, {0x5A, 0x11, 0x00, 0x00}), (Bytes{0x0E}));
  EXPECT_EQ(answer(d, {0x5A, 0x12, 0x00, 0x00}), (Bytes{0x03, 0xFF, 0x03, 0xFF}));
  EXPECT_EQ(answer(d, {0x5A, 0x02, 0x00, 0x00}), Bytes{});  // SRF08 address change: not emulated
  const std::uint8_t id = reg("device_id");
  EXPECT_EQ(answer(d, {0x55, 0x21, id, 0x01}), (Bytes{0xDB}));
  const Bytes next = answer(d, {0x54, 0x21, 0x01});  // I2C_MUL reads on at id + 1
  EXPECT_EQ(next, answer(d, {0x55, 0x21, static_cast<std::uint8_t>(id + 1), 0x01}));
  EXPECT_EQ(answer(d, {0x58, 0x20}), Bytes{});  // no I2C_TEST on the USB-I2C
  // A USB-ISS's ISS_VERSION (2 bytes) is half a USB-I2C command: no answer.
  EXPECT_EQ(answer(d, {0x5A, 0x01}), Bytes{});
}

// ---------------------------------------------------------------- open

TEST(DevantechOpen, UsbIssInitSequenceByteByByte) {
  Emulated e("usb-iss");
  const AdapterInfo info = open_adapter(e.line, *e.codec, quick());
  // ISS_VERSION, GET_SER_NUM, ISS_MODE 100 kHz hardware I2C with I/O1, I/O2 as inputs.
  EXPECT_EQ(e.line.sent, (Bytes{0x5A, 0x01, 0x5A, 0x03, 0x5A, 0x02, 0x60, 0x0A}));
  EXPECT_EQ(info.firmware, 8);
  EXPECT_EQ(info.mode_at_open, 0x40);  // the power-up mode
  EXPECT_EQ(info.mode, 0x60);
  EXPECT_TRUE(info.i2c_test);
  EXPECT_THAT(info.description, HasSubstr("USB-ISS serial 00000001, firmware 8"));
  EXPECT_EQ(e.translator.device().adapter()->mode(), 0x60);
  // At 400 kHz: 5A 02 70 0A.
  Emulated fast("usb-iss");
  AdapterOpenOptions o = quick();
  o.i2c_hz = 400e3;
  open_adapter(fast.line, *fast.codec, o);
  EXPECT_EQ(Bytes(fast.line.sent.end() - 4, fast.line.sent.end()), (Bytes{0x5A, 0x02, 0x70, 0x0A}));
}

TEST(DevantechOpen, UsbI2cInitSequenceByteByByte) {
  Emulated e("usb-i2c");
  const AdapterInfo info = open_adapter(e.line, *e.codec, quick());
  EXPECT_EQ(e.line.sent, (Bytes{0x5A, 0x01, 0x00, 0x00}));
  EXPECT_EQ(info.firmware, 6);
  EXPECT_FALSE(info.i2c_test);
}

TEST(DevantechOpen, AUsbI2cOpenedAsUsbIssIsRefusedAndNamed) {
  Emulated e("usb-i2c");
  const auto iss = make_codec("usb-iss");
  try {
    open_adapter(e.line, *iss, quick());
    FAIL() << "no throw";
  } catch (const AdapterError& err) {
    EXPECT_THAT(err.what(), HasSubstr("not a USB-ISS"));
    EXPECT_THAT(err.what(), HasSubstr("a Devantech USB-I2C (firmware revision 6)"));
    EXPECT_THAT(err.what(), HasSubstr("--dialect usb-i2c"));
    EXPECT_THAT(err.what(), HasSubstr("inproc:usb-i2c"));
  }
}

TEST(DevantechOpen, AUsbIssOpenedAsUsbI2cIsRefusedAndNamed) {
  Emulated e("usb-iss");
  const auto usb_i2c = make_codec("usb-i2c");
  try {
    open_adapter(e.line, *usb_i2c, quick());
    FAIL() << "no throw";
  } catch (const AdapterError& err) {
    EXPECT_THAT(err.what(), HasSubstr("not a USB-I2C"));
    EXPECT_THAT(err.what(), HasSubstr("07 08 40"));
    EXPECT_THAT(err.what(), HasSubstr("a Devantech USB-ISS"));
    EXPECT_THAT(err.what(), HasSubstr("--dialect usb-iss"));
  }
}

TEST(DevantechOpen, TheCheckedDialectOpenedAsUsbIssTimesOutPointingToIdentify) {
  Emulated e("checked");
  const auto iss = make_codec("usb-iss");
  try {
    open_adapter(e.line, *iss, quick());
    FAIL() << "no throw";
  } catch (const TimeoutError& err) {
    EXPECT_THAT(err.what(), HasSubstr("no answer to ISS_VERSION (5A 01)"));
    EXPECT_THAT(err.what(), HasSubstr("identify` tries every known dialect"));
  }
}

namespace {
/// A line whose answers are scripted: for the replies no emulated adapter gives (an
/// ISS_MODE NACK with an internal error, a wrong module id).
class ScriptedLine final : public Transport {
 public:
  explicit ScriptedLine(std::deque<Bytes> answers) : answers_(std::move(answers)) {}
  void write(std::span<const std::uint8_t>) override {
    if (answers_.empty()) return;
    rx_.insert(rx_.end(), answers_.front().begin(), answers_.front().end());
    answers_.pop_front();
  }
  std::size_t read_some(std::span<std::uint8_t> buffer, double) override {
    const std::size_t n = std::min(buffer.size(), rx_.size());
    std::copy_n(rx_.begin(), n, buffer.begin());
    rx_.erase(rx_.begin(), rx_.begin() + static_cast<std::ptrdiff_t>(n));
    return n;
  }
  void discard_input() override { rx_.clear(); }
  const std::string& name() const override { return name_; }

 private:
  std::deque<Bytes> answers_;
  Bytes rx_;
  std::string name_{"scripted"};
};
}  // namespace

TEST(DevantechOpen, EveryReplyByteIsInterpreted) {
  const auto iss = make_codec("usb-iss");
  const Bytes serial{0x30, 0x30, 0x30, 0x30, 0x30, 0x30, 0x34, 0x32};
  {
    ScriptedLine line({{0x07, 0x08, 0x40}, serial, {0x00, 0x06}});
    try {
      open_adapter(line, *iss, quick());
      FAIL() << "no throw";
    } catch (const AdapterError& e) {
      EXPECT_THAT(e.what(), HasSubstr("refused ISS_MODE 5A 02 60 0A: NACK, reason 0x06 Internal Error 1"));
      EXPECT_THAT(e.what(), HasSubstr("serial 00000042"));
    }
  }
  {
    ScriptedLine line({{0x07, 0x08, 0x40}, serial, {0xFF, 0x01}});  // an ACK's second byte "will be just 0x00"
    EXPECT_THROW(open_adapter(line, *iss, quick()), AdapterError);
  }
  {
    ScriptedLine line({{0x09, 0x01, 0x40}});
    try {
      open_adapter(line, *iss, quick());
      FAIL() << "no throw";
    } catch (const AdapterError& e) {
      EXPECT_THAT(e.what(), HasSubstr("answered 09 01 40"));
      EXPECT_THAT(e.what(), HasSubstr("module id 07"));
    }
  }
  {
    ScriptedLine line({{0x07, 0x08, 0x40}, {0x30, 0x30, 0x41}});  // serial number not 8 digits
    EXPECT_THROW(open_adapter(line, *iss, quick()), AdapterError);
  }
  {
    ScriptedLine line({{0x07, 0x03, 0x00}, serial, {0xFF, 0x00}});  // firmware 3, in I/O mode
    const AdapterInfo info = open_adapter(line, *iss, quick());
    EXPECT_FALSE(info.i2c_test);
    EXPECT_THAT(info.description, HasSubstr("was in I/O mode, now 100 kHz hardware I2C"));
  }
}

// ---------------------------------------------------------------- scan

TEST(DevantechScan, UsesI2cTestFromFirmwareFiveAndFallsBackBefore) {
  for (const int firmware : {8, 4}) {
    SCOPED_TRACE(firmware);
    Emulated e("usb-iss", firmware);
    TranslatorClientOptions o;
    o.timeout_ms = 20.0;  // firmware 4 never answers an I2C_TEST: it must not be sent
    TranslatorClient client(e.line, *e.codec, o);
    client.set_adapter(open_adapter(e.line, *e.codec, quick()));
    ModuleBus bus(client);
    EXPECT_EQ(bus.scan(), (std::vector<std::uint8_t>{0x10, 0x11, 0x12, 0x13, 0x14, 0x15}));
    const DeviceStats& stats = e.translator.device().stats();
    if (firmware >= 5) {
      EXPECT_EQ(stats.adapter_commands, 3u + 112u);  // set-up + one I2C_TEST per address 0x08..0x77
      EXPECT_EQ(stats.frames, 6u);                   // device_id of the six that answered
    } else {
      EXPECT_EQ(stats.adapter_commands, 3u);
      EXPECT_EQ(stats.frames, 112u);                 // device_id of every address (absent: FF)
    }
    EXPECT_EQ(client.stats().timeouts, 0u);
  }
}

TEST(DevantechScan, UsbI2cReadsDeviceIdOfEveryAddress) {
  Emulated e("usb-i2c");
  TranslatorClient client(e.line, *e.codec);
  client.set_adapter(open_adapter(e.line, *e.codec, quick()));
  ModuleBus bus(client);
  EXPECT_EQ(bus.scan().size(), 6u);
  EXPECT_FALSE(client.can_probe());
  EXPECT_EQ(e.translator.device().stats().frames, 112u);
}
