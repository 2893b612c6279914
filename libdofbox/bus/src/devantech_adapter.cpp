#include "dofbox/bus/devantech_adapter.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "dofbox/base/errors.hpp"
#include "dofbox/bus/bus_errors.hpp"
#include "dofbox/bus/dialect_description.hpp"

namespace dofbox {

namespace {

std::string hex(std::span<const std::uint8_t> bytes) {
  if (bytes.empty()) return "nothing";
  return fmt::format("{:02X}", fmt::join(bytes, " "));
}

/// Bytes a wrong device may add after the answer we wait for are collected for this
/// long of silence, so that the error can show the whole answer.
constexpr double kTrailingQuiet_ms = 20.0;
constexpr std::size_t kMaxAnswer = 64;

/// Sends `request` and returns what came back: up to `expected` bytes within
/// timeout_ms, plus whatever followed within kTrailingQuiet_ms.
std::vector<std::uint8_t> ask(Transport& transport, std::span<const std::uint8_t> request, std::size_t expected,
                              double timeout_ms) {
  transport.discard_input();
  transport.write(request);
  std::vector<std::uint8_t> got(expected);
  got.resize(transport.read(got, timeout_ms));
  if (got.empty()) return got;
  std::array<std::uint8_t, kMaxAnswer> more{};
  while (got.size() < kMaxAnswer) {
    const std::size_t n = transport.read_some(std::span(more).first(kMaxAnswer - got.size()), kTrailingQuiet_ms);
    if (n == 0) break;
    got.insert(got.end(), more.begin(), more.begin() + static_cast<std::ptrdiff_t>(n));
  }
  return got;
}

BusLocation at(const Transport& t) { return BusLocation{t.name(), {}, {}}; }

const std::array<std::uint8_t, 2> kIssVersionCommand{kIssCommand, kIssVersion};
const std::array<std::uint8_t, 2> kIssSerialCommand{kIssCommand, kIssGetSerial};
// usb_i2c_tech.htm: the I2C_USB command is 4 bytes, the two data bytes unused here.
const std::array<std::uint8_t, 4> kUsbI2cRevisionCommand{kUsbI2cCommand, kUsbI2cRevision, 0x00, 0x00};

std::string iss_version_text(std::span<const std::uint8_t> v) {
  return fmt::format("module id {}, firmware {}, mode 0x{:02X} ({})", v[0], v[1], v[2], iss_mode_name(v[2]));
}

std::string iss_mode_error(std::uint8_t reason) {
  switch (reason) {
    case kIssErrorUnknownCommand: return "0x05 Unknown Command";
    case kIssErrorInternal1: return "0x06 Internal Error 1";
    case kIssErrorInternal2: return "0x07 Internal Error 2";
    default: return fmt::format("0x{:02X} (not a reason usb_iss_tech.htm lists)", reason);
  }
}

AdapterInfo open_usb_iss(Transport& transport, const TranslatorCodec& codec, const AdapterOpenOptions& o) {
  AdapterInfo info;
  info.dialect = std::string(codec.name());
  // 1. ISS_VERSION: "Send 0x5A, 0x01. Receive 0x07, 0x02, 0x40."
  const auto v = ask(transport, kIssVersionCommand, 3, o.timeout_ms);
  if (v.empty()) {
    // A USB-I2C waits for the 4 bytes of its own 5A command: complete its revision
    // command to name it.
    const auto r = ask(transport, kUsbI2cRevisionCommand, 1, o.timeout_ms);
    if (r.size() == 1) {
      throw AdapterError(at(transport),
                         fmt::format("not a USB-ISS: ISS_VERSION (5A 01) got no answer within {} ms, but the "
                                     "USB-I2C's revision command (5A 01 00 00) was answered {}: a Devantech "
                                     "USB-I2C (firmware revision {}) is on this port; use --dialect usb-i2c",
                                     o.timeout_ms, hex(r), r[0]));
    }
    throw TimeoutError(at(transport),
                       fmt::format("no answer to ISS_VERSION (5A 01) nor to the USB-I2C's revision command "
                                   "(5A 01 00 00) within {} ms (then: {}): is a USB-ISS plugged in on this port? "
                                   "(`dofbox --port {} identify` tries every known dialect)",
                                   o.timeout_ms, hex(r), transport.name()),
                       0, 3, o.timeout_ms);
  }
  if (v.size() != 3 || v[0] != kIssModuleId) {
    const bool usb_i2c_like = v.size() == 1;
    throw AdapterError(at(transport),
                       fmt::format("not a USB-ISS: ISS_VERSION (5A 01) was answered {} ({} byte{}); a USB-ISS "
                                   "answers 3 bytes, module id 07, firmware, mode{}",
                                   hex(v), v.size(), v.size() == 1 ? "" : "s",
                                   usb_i2c_like ? " (one byte is what a USB-I2C sends for its revision "
                                                  "command: --dialect usb-i2c?)"
                                                : ""));
  }
  info.firmware = v[1];
  info.mode_at_open = v[2];
  // 2. GET_SER_NUM: "The received serial number will always be ASCII digits in the
  // range "0" to "9" ( 0x30 to 0x39 )."
  const auto serial = ask(transport, kIssSerialCommand, 8, o.timeout_ms);
  const bool digits = serial.size() == 8 && std::all_of(serial.begin(), serial.end(), [](std::uint8_t b) {
                        return b >= 0x30 && b <= 0x39;
                      });
  if (!digits) {
    throw AdapterError(at(transport),
                       fmt::format("USB-ISS ({}): GET_SER_NUM (5A 03) answered {}; the specification promises "
                                   "8 ASCII digits",
                                   iss_version_text(v), hex(serial)));
  }
  const std::string serial_number(serial.begin(), serial.end());
  // 3. ISS_MODE: the I2C mode of the bus clock, I/O1 and I/O2 as inputs.
  info.mode = iss_i2c_mode(o.i2c_hz);
  const auto command = iss_mode_command(info.mode);
  const auto m = ask(transport, command, 2, o.timeout_ms);
  if (m.size() == 2 && m[0] == kIssNack) {
    throw AdapterError(at(transport), fmt::format("the USB-ISS ({}, serial {}) refused ISS_MODE {}: NACK, reason {}",
                                                  iss_version_text(v), serial_number, hex(command),
                                                  iss_mode_error(m[1])));
  }
  if (m.size() != 2 || m[0] != kIssAck || m[1] != 0x00) {
    throw AdapterError(at(transport),
                       fmt::format("USB-ISS ({}, serial {}): ISS_MODE {} was answered {}; the specification's "
                                   "answers are FF 00 (ACK) or 00 and a reason (NACK)",
                                   iss_version_text(v), serial_number, hex(command), hex(m)));
  }
  info.i2c_test = info.firmware >= kIssFirstFirmwareWithI2cTest;
  info.description = fmt::format("USB-ISS serial {}, firmware {}, was in {}, now {}{}", serial_number, info.firmware,
                                 iss_mode_name(info.mode_at_open), iss_mode_name(info.mode),
                                 info.i2c_test ? "" : " (no I2C_TEST before firmware 5: scan reads device_id)");
  return info;
}

AdapterInfo open_usb_i2c(Transport& transport, const TranslatorCodec& codec, const AdapterOpenOptions& o) {
  AdapterInfo info;
  info.dialect = std::string(codec.name());
  const auto r = ask(transport, kUsbI2cRevisionCommand, 1, o.timeout_ms);
  if (r.empty()) {
    throw TimeoutError(at(transport),
                       fmt::format("no answer to the USB-I2C's revision command (5A 01 00 00) within {} ms: is a "
                                   "USB-I2C plugged in on this port (19200 baud 8N2)? (`dofbox --port {} "
                                   "identify` tries every known dialect)",
                                   o.timeout_ms, transport.name()),
                       0, 1, o.timeout_ms);
  }
  if (r.size() == 3 && r[0] == kIssModuleId) {
    throw AdapterError(at(transport),
                       fmt::format("not a USB-I2C: its revision command (5A 01 00 00) was answered {}, the "
                                   "USB-ISS's ISS_VERSION reply ({}): a Devantech USB-ISS is on this port; use "
                                   "--dialect usb-iss",
                                   hex(r), iss_version_text(r)));
  }
  if (r.size() != 1) {
    throw AdapterError(at(transport), fmt::format("not a USB-I2C: its revision command (5A 01 00 00) was answered "
                                                  "{} ({} bytes); a USB-I2C answers one byte, its revision",
                                                  hex(r), r.size()));
  }
  info.firmware = r[0];
  info.description = fmt::format("USB-I2C firmware revision {}, 19200 baud 8N2, 100 kHz I2C", info.firmware);
  return info;
}

std::string pattern_text(const std::vector<std::optional<std::uint8_t>>& pattern) {
  std::string out;
  for (const auto& b : pattern) out += (out.empty() ? "" : " ") + (b ? fmt::format("{:02X}", *b) : std::string("??"));
  return out;
}

// A dialect file's handshake: each step sent, its answer checked against the pattern.
AdapterInfo open_described(Transport& transport, const DialectDescription& d, const AdapterOpenOptions& o) {
  AdapterInfo info;
  info.dialect = d.name;
  std::vector<std::string> answers;
  for (const HandshakeStep& step : d.handshake) {
    const auto got = ask(transport, step.send, step.expect.size(), o.timeout_ms);
    if (got.empty()) {
      throw TimeoutError(at(transport),
                         fmt::format("no answer to {} ({}) within {} ms: is {} ({}) on this port? (`dofbox --port {} "
                                     "identify` tries every known dialect)",
                                     step.name, hex(step.send), o.timeout_ms, d.name, d.file, transport.name()),
                         0, step.expect.size(), o.timeout_ms);
    }
    bool matches = got.size() == step.expect.size();
    for (std::size_t i = 0; matches && i < got.size(); ++i) matches = !step.expect[i] || *step.expect[i] == got[i];
    if (!matches) {
      throw AdapterError(at(transport), fmt::format("not {}: {} ({}) was answered {}; the dialect file {} expects {}",
                                                    d.name, step.name, hex(step.send), hex(got), d.file,
                                                    pattern_text(step.expect)));
    }
    answers.push_back(fmt::format("{} {}", step.name, hex(got)));
  }
  info.i2c_test = !d.probe_request.empty();
  info.description = fmt::format("{} (dialect file {}){}{}", d.description, d.file, answers.empty() ? "" : ": ",
                                 fmt::join(answers, ", "));
  return info;
}

}  // namespace

std::uint8_t iss_i2c_mode(double i2c_hz) {
  // The hardware port where it exists: it supports clock stretching.
  struct Entry {
    double hz;
    std::uint8_t mode;
  };
  constexpr std::array<Entry, 5> kModes{{{20e3, kIssModeI2cS20kHz},
                                         {50e3, kIssModeI2cS50kHz},
                                         {100e3, kIssModeI2cH100kHz},
                                         {400e3, kIssModeI2cH400kHz},
                                         {1000e3, kIssModeI2cH1000kHz}}};
  for (const Entry& e : kModes) {
    if (std::abs(i2c_hz - e.hz) < 1.0) return e.mode;
  }
  throw RangeError(fmt::format("I2C clock {} Hz: the USB-ISS has fixed clocks only (20, 50, 100, 400, 1000 kHz)",
                               i2c_hz));
}

std::string iss_mode_name(std::uint8_t mode) {
  switch (mode) {
    case kIssModeIo: return "I/O mode";
    case kIssModeI2cS20kHz: return "20 kHz software I2C";
    case kIssModeI2cS50kHz: return "50 kHz software I2C";
    case kIssModeI2cS100kHz: return "100 kHz software I2C";
    case kIssModeI2cS400kHz: return "400 kHz software I2C";
    case kIssModeI2cH100kHz: return "100 kHz hardware I2C";
    case kIssModeI2cH400kHz: return "400 kHz hardware I2C";
    case kIssModeI2cH1000kHz: return "1000 kHz hardware I2C";
    case kIssModeSerial: return "serial + I/O mode";
    default: break;
  }
  if (mode >= kIssModeSpi && mode <= kIssModeSpi + 3) return "SPI mode";
  if (mode >= 0x21 && mode <= 0x81 && (mode & 0x0F) == 1) {
    return iss_mode_name(static_cast<std::uint8_t>(mode - 1)) + " + serial";
  }
  return fmt::format("mode 0x{:02X}", mode);
}

std::vector<std::uint8_t> iss_mode_command(std::uint8_t i2c_mode, std::uint8_t io_type) {
  return {kIssCommand, kIssMode, i2c_mode, io_type};
}

AdapterInfo open_adapter(Transport& transport, const TranslatorCodec& codec, const AdapterOpenOptions& options) {
  if (const DialectDescription* d = codec.description()) return open_described(transport, *d, options);
  const std::string_view name = codec.name();
  if (name == "usb-iss") return open_usb_iss(transport, codec, options);
  if (name == "usb-i2c") return open_usb_i2c(transport, codec, options);
  AdapterInfo info;
  info.dialect = std::string(name);
  info.description = name == "checked" ? "checked dialect, the toolkit's own (no set-up command)"
                                       : fmt::format("{} dialect (no set-up command)", name);
  return info;
}

}  // namespace dofbox
