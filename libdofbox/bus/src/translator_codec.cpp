#include "dofbox/bus/translator_codec.hpp"

#include <array>
#include <filesystem>
#include <optional>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "dofbox/base/errors.hpp"
#include "dofbox/base/install_paths.hpp"
#include "dofbox/bus/bus_errors.hpp"
#include "dofbox/bus/dialect_description.hpp"

namespace dofbox {

std::string_view to_string(I2cStatus status) {
  switch (status) {
    case I2cStatus::ack: return "ACK";
    case I2cStatus::nack: return "NACK";
    case I2cStatus::absent: return "absent (address not acknowledged)";
  }
  return "?";
}

I2cRequest I2cRequest::write(std::uint8_t address, std::uint8_t reg,
                             std::span<const std::uint8_t> data) {
  return I2cRequest{I2cDirection::write, address, reg, data.size(),
                    std::vector<std::uint8_t>(data.begin(), data.end())};
}

I2cRequest I2cRequest::read(std::uint8_t address, std::uint8_t reg, std::size_t length) {
  return I2cRequest{I2cDirection::read, address, reg, length, {}};
}

namespace {

constexpr std::array<std::uint8_t, 256> make_crc_table() {
  std::array<std::uint8_t, 256> table{};
  for (int i = 0; i < 256; ++i) {
    auto crc = static_cast<std::uint8_t>(i);
    for (int bit = 0; bit < 8; ++bit) {
      crc = static_cast<std::uint8_t>((crc & 0x80) ? (crc << 1) ^ 0x07 : crc << 1);
    }
    table[static_cast<std::size_t>(i)] = crc;
  }
  return table;
}
constexpr auto kCrcTable = make_crc_table();

BusLocation location(const I2cRequest& request) {
  return BusLocation{{}, request.address, request.reg};
}

void check_request(const I2cRequest& request) {
  if (request.address > kMaxI2cAddress) {
    throw RangeError(fmt::format("I2C address 0x{:02x} is not a 7-bit address (max 0x{:02x})",
                                 request.address, kMaxI2cAddress));
  }
  if (request.length == 0 || request.length > kMaxTransactionBytes) {
    throw RangeError(fmt::format(
        "module 0x{:02x} register 0x{:02x}: transaction length {} outside 1..{}",
        request.address, request.reg, request.length, kMaxTransactionBytes));
  }
  if (request.direction == I2cDirection::write && request.data.size() != request.length) {
    throw RangeError(fmt::format(
        "module 0x{:02x} register 0x{:02x}: write of length {} carries {} data bytes",
        request.address, request.reg, request.length, request.data.size()));
  }
  if (request.direction == I2cDirection::read && !request.data.empty()) {
    throw RangeError(fmt::format("module 0x{:02x} register 0x{:02x}: a read carries no data",
                                 request.address, request.reg));
  }
}

// The Devantech body shared by both dialects: 55 addr|rw reg n [data].
std::vector<std::uint8_t> devantech_body(const I2cRequest& request) {
  check_request(request);
  std::vector<std::uint8_t> frame;
  frame.reserve(5 + request.data.size());
  frame.push_back(kI2cAd1Command);
  frame.push_back(static_cast<std::uint8_t>(
      (request.address << 1) | (request.direction == I2cDirection::read ? 1 : 0)));
  frame.push_back(request.reg);
  frame.push_back(static_cast<std::uint8_t>(request.length));
  frame.insert(frame.end(), request.data.begin(), request.data.end());
  return frame;
}

std::size_t body_size(const I2cRequest& request) {
  return 4 + (request.direction == I2cDirection::write ? request.length : 0);
}

// Device side: header of a Devantech frame. Returns the body size, or 0 for garbage,
// or SIZE_MAX when more bytes are needed to tell.
constexpr std::size_t kNeedMore = static_cast<std::size_t>(-1);
std::size_t parse_header(std::span<const std::uint8_t> buffer, I2cRequest& request) {
  if (buffer.empty()) return kNeedMore;
  if (buffer[0] != kI2cAd1Command) return 0;
  if (buffer.size() < 4) return kNeedMore;
  const std::size_t n = buffer[3];
  if (n == 0 || n > kMaxTransactionBytes) return 0;
  request.direction = (buffer[1] & 1) ? I2cDirection::read : I2cDirection::write;
  request.address = static_cast<std::uint8_t>(buffer[1] >> 1);
  request.reg = buffer[2];
  request.length = n;
  request.data.clear();
  return body_size(request);
}

RequestParse garbage(bool crc_failed = false) {
  RequestParse out;
  out.kind = RequestParse::Kind::garbage;
  out.consumed = 1;
  out.crc_failed = crc_failed;
  return out;
}

void check_reply_size(const I2cRequest& request, std::span<const std::uint8_t> reply,
                      std::size_t expected) {
  if (reply.size() != expected) {
    throw ProtocolError(location(request),
                        fmt::format("reply of {} bytes, expected {}", reply.size(), expected));
  }
}

}  // namespace

std::uint8_t crc8(std::span<const std::uint8_t> bytes, std::uint8_t init) {
  std::uint8_t crc = init;
  for (std::uint8_t b : bytes) crc = kCrcTable[static_cast<std::uint8_t>(crc ^ b)];
  return crc;
}

// ---------------------------------------------------------------- Devantech

std::vector<std::uint8_t> DevantechCodec::encode_request(const I2cRequest& request) const {
  return devantech_body(request);
}

std::size_t DevantechCodec::request_size(const I2cRequest& request) const {
  return body_size(request);
}

std::size_t DevantechCodec::reply_size(const I2cRequest& request) const {
  return request.direction == I2cDirection::write ? 1 : request.length;
}

I2cReply DevantechCodec::decode_reply(const I2cRequest& request,
                                      std::span<const std::uint8_t> reply) const {
  check_reply_size(request, reply, reply_size(request));
  if (request.direction == I2cDirection::write) {
    return I2cReply{reply[0] != 0 ? I2cStatus::ack : I2cStatus::nack, {}};
  }
  return I2cReply{I2cStatus::ack, std::vector<std::uint8_t>(reply.begin(), reply.end())};
}

RequestParse DevantechCodec::parse_request(std::span<const std::uint8_t> buffer) const {
  RequestParse out;
  const std::size_t size = parse_header(buffer, out.request);
  if (size == kNeedMore) return out;
  if (size == 0) return garbage();
  if (buffer.size() < size) return out;
  if (out.request.direction == I2cDirection::write) {
    out.request.data.assign(buffer.begin() + 4, buffer.begin() + static_cast<std::ptrdiff_t>(size));
  }
  out.kind = RequestParse::Kind::frame;
  out.consumed = size;
  return out;
}

std::vector<std::uint8_t> DevantechCodec::encode_reply(const I2cRequest& request,
                                                       const I2cReply& reply) const {
  if (request.direction == I2cDirection::write) {
    return {static_cast<std::uint8_t>(reply.status == I2cStatus::ack ? 0x01 : 0x00)};
  }
  if (reply.status != I2cStatus::ack) {
    return std::vector<std::uint8_t>(request.length, 0xff);  // SDA idles high
  }
  std::vector<std::uint8_t> out(reply.data.begin(), reply.data.end());
  out.resize(request.length, 0xff);
  return out;
}

// ---------------------------------------------------------------- probes (default: none)

std::vector<std::uint8_t> TranslatorCodec::encode_probe(std::uint8_t address) const {
  throw Error(fmt::format("dialect {} has no probe command (address 0x{:02x})", name(), address));
}

bool TranslatorCodec::decode_probe(std::uint8_t address, std::span<const std::uint8_t>) const {
  throw Error(fmt::format("dialect {} has no probe command (address 0x{:02x})", name(), address));
}

// ---------------------------------------------------------------- USB-ISS

namespace {

// Device side: `need` bytes make the command at the start of buffer complete.
RequestParse command_of(std::span<const std::uint8_t> buffer, std::size_t need) {
  RequestParse out;
  if (buffer.size() < need) return out;  // incomplete
  out.kind = RequestParse::Kind::adapter_command;
  out.consumed = need;
  out.command.assign(buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(need));
  return out;
}

// I2C_SGL, I2C_AD0 / I2C_MUL, I2C_AD2: the framing both adapters share
// (usb_iss_i2c_tech.htm; usb_i2c_tech.htm "Commands"). Returns nullopt for other bytes.
std::optional<RequestParse> parse_shared_i2c_command(std::span<const std::uint8_t> buffer,
                                                     bool ad0_writes) {
  const std::uint8_t c = buffer[0];
  if (c == 0x53) {  // I2C_SGL addr+R/W [data]: "53 40 00" writes, "53 41" reads one byte
    if (buffer.size() < 2) return RequestParse{};
    return command_of(buffer, (buffer[1] & 1) ? 2 : 3);
  }
  if (c == 0x54) {  // I2C_AD0 addr+R/W n [data]: "54 30 04 12 34 56 78", "54 F1 02"
    if (buffer.size() < 3) return RequestParse{};
    const std::size_t n = buffer[2];
    const bool read = buffer[1] & 1;
    if (n == 0 || n > kMaxTransactionBytes || (!read && !ad0_writes)) return garbage();
    return command_of(buffer, read ? 3 : 3 + n);
  }
  if (c == 0x56) {  // I2C_AD2 addr+R/W hi lo n [data]: writes <= 59 bytes, reads <= 64
    if (buffer.size() < 5) return RequestParse{};
    const std::size_t n = buffer[4];
    const bool read = buffer[1] & 1;
    if (n == 0 || n > (read ? 64u : 59u)) return garbage();
    return command_of(buffer, read ? 5 : 5 + n);
  }
  return std::nullopt;
}

}  // namespace

std::vector<std::uint8_t> UsbIssCodec::encode_probe(std::uint8_t address) const {
  if (address > kMaxI2cAddress) {
    throw RangeError(fmt::format("I2C address 0x{:02x} is not a 7-bit address (max 0x{:02x})", address,
                                 kMaxI2cAddress));
  }
  // usb_iss_i2c_tech.htm: "I2C_TEST Device I2C Address / 0x58 0xA0" (the 8-bit form).
  return {0x58, static_cast<std::uint8_t>(address << 1)};
}

bool UsbIssCodec::decode_probe(std::uint8_t address, std::span<const std::uint8_t> reply) const {
  if (reply.size() != 1) {
    throw ProtocolError(BusLocation{{}, address, {}},
                        fmt::format("I2C_TEST reply of {} bytes, expected 1", reply.size()));
  }
  return reply[0] != 0;  // "zero if no device is detected or non-zero if the device was detected"
}

RequestParse UsbIssCodec::parse_request(std::span<const std::uint8_t> buffer) const {
  if (buffer.empty()) return {};
  const std::uint8_t c = buffer[0];
  if (c == kI2cAd1Command) return DevantechCodec::parse_request(buffer);
  if (auto shared = parse_shared_i2c_command(buffer, /*ad0_writes=*/true)) return *shared;
  if (c == 0x58) return command_of(buffer, 2);  // I2C_TEST addr
  if (c == 0x5A) {                              // USB-ISS setup commands (usb_iss_tech.htm)
    if (buffer.size() < 2) return {};
    switch (buffer[1]) {
      case 0x01:  // ISS_VERSION
      case 0x03:  // GET_SER_NUM
        return command_of(buffer, 2);
      case 0x02: {  // ISS_MODE mode ...: its length depends on the mode
        if (buffer.size() < 3) return {};
        const std::uint8_t mode = buffer[2];
        // I2C + SERIAL (e.g. 0x71): "This is a 5 byte setup command" (divisor hi, lo);
        // IO_MODE + SERIAL (0x01): "This is a 6 byte setup command"; every other mode
        // (I2C 0x20..0x80, IO_MODE 0x00, IO_CHANGE 0x10, SPI 0x90..0x93) is 4 bytes,
        // and so, by this emulator's choice, is an unknown mode (answered 00 05).
        const bool i2c = mode >= 0x20 && mode <= 0x80 && (mode & 0x0F) <= 1;
        if (i2c && (mode & 0x01)) return command_of(buffer, 5);
        if (mode == 0x01) return command_of(buffer, 6);
        return command_of(buffer, 4);
      }
      default:
        return garbage();
    }
  }
  return garbage();
}

// ---------------------------------------------------------------- USB-I2C

RequestParse UsbI2cCodec::parse_request(std::span<const std::uint8_t> buffer) const {
  if (buffer.empty()) return {};
  const std::uint8_t c = buffer[0];
  if (c == kI2cAd1Command) return DevantechCodec::parse_request(buffer);
  // usb_i2c_tech.htm: I2C_MUL (0x54) "Read multiple bytes without setting new address".
  if (auto shared = parse_shared_i2c_command(buffer, /*ad0_writes=*/false)) return *shared;
  if (c == 0x5A) return command_of(buffer, 4);  // I2C_USB: 5A command data1 data2
  return garbage();
}

// ---------------------------------------------------------------- Checked

// Checked request: the Devantech header, its CRC H, then (writes) the data and C, the
// CRC of header + data (= the CRC of the data started from H). H protects the fields
// that fix the frame's length (R/W bit, n): without it a flipped length could make a
// shorter frame whose last byte happens to match (1 in 256).
std::vector<std::uint8_t> CheckedCodec::encode_request(const I2cRequest& request) const {
  const std::vector<std::uint8_t> body = devantech_body(request);
  std::vector<std::uint8_t> frame(body.begin(), body.begin() + 4);
  frame.push_back(crc8(frame));
  if (request.direction == I2cDirection::write) {
    frame.insert(frame.end(), body.begin() + 4, body.end());
    frame.push_back(crc8(body));
  }
  return frame;
}

std::size_t CheckedCodec::request_size(const I2cRequest& request) const {
  return request.direction == I2cDirection::write ? 5 + request.length + 1 : 5;
}

std::size_t CheckedCodec::reply_size(const I2cRequest& request) const {
  return request.direction == I2cDirection::write ? 2 : request.length + 2;
}

I2cReply CheckedCodec::decode_reply(const I2cRequest& request,
                                    std::span<const std::uint8_t> reply) const {
  check_reply_size(request, reply, reply_size(request));
  const std::uint8_t request_crc = crc8(devantech_body(request));
  const auto body = reply.first(reply.size() - 1);
  const std::uint8_t expected = crc8(body, request_crc);
  if (reply.back() != expected) {
    throw ProtocolError(location(request),
                        fmt::format("reply CRC 0x{:02x}, expected 0x{:02x}: corrupted reply or "
                                    "a reply to another request ({:02x})",
                                    reply.back(), expected, fmt::join(reply, " ")));
  }
  I2cReply out;
  switch (reply[0]) {
    case kCheckedStatusAck: out.status = I2cStatus::ack; break;
    case kCheckedStatusNack: out.status = I2cStatus::nack; break;
    case kCheckedStatusAbsent: out.status = I2cStatus::absent; break;
    default:
      throw ProtocolError(location(request),
                          fmt::format("unknown reply status 0x{:02x}", reply[0]));
  }
  if (request.direction == I2cDirection::read && out.status == I2cStatus::ack) {
    out.data.assign(body.begin() + 1, body.end());
  }
  return out;
}

RequestParse CheckedCodec::parse_request(std::span<const std::uint8_t> buffer) const {
  RequestParse out;
  const std::size_t size = parse_header(buffer, out.request);
  if (size == kNeedMore) return out;
  if (size == 0) return garbage();
  if (buffer.size() < 5) return out;
  if (crc8(buffer.first(4)) != buffer[4]) return garbage(/*crc_failed=*/true);
  if (out.request.direction == I2cDirection::read) {
    out.kind = RequestParse::Kind::frame;
    out.consumed = 5;
    return out;
  }
  const std::size_t n = out.request.length;
  if (buffer.size() < 5 + n + 1) return out;
  const auto data = buffer.subspan(5, n);
  if (crc8(data, buffer[4]) != buffer[5 + n]) return garbage(/*crc_failed=*/true);
  out.request.data.assign(data.begin(), data.end());
  out.kind = RequestParse::Kind::frame;
  out.consumed = 5 + n + 1;
  return out;
}

std::vector<std::uint8_t> CheckedCodec::encode_reply(const I2cRequest& request,
                                                     const I2cReply& reply) const {
  std::vector<std::uint8_t> out;
  switch (reply.status) {
    case I2cStatus::ack: out.push_back(kCheckedStatusAck); break;
    case I2cStatus::nack: out.push_back(kCheckedStatusNack); break;
    case I2cStatus::absent: out.push_back(kCheckedStatusAbsent); break;
  }
  if (request.direction == I2cDirection::read) {
    for (std::size_t i = 0; i < request.length; ++i) {
      const bool have = reply.status == I2cStatus::ack && i < reply.data.size();
      out.push_back(have ? reply.data[i] : 0x00);
    }
  }
  out.push_back(crc8(out, crc8(devantech_body(request))));
  return out;
}

const std::vector<std::string>& known_dialects() {
  static const std::vector<std::string> names{"checked", "usb-iss", "usb-i2c", "devantech"};
  return names;
}

std::unique_ptr<TranslatorCodec> make_codec(std::string_view dialect) {
  if (dialect == "checked") return std::make_unique<CheckedCodec>();
  // "devantech" (the plain I2C_AD1 dialect of the first version) is the USB-ISS: its
  // frames are unchanged, and the adapter is now also identified and set up at open.
  if (dialect == "usb-iss" || dialect == "devantech") return std::make_unique<UsbIssCodec>();
  if (dialect == "usb-i2c") return std::make_unique<UsbI2cCodec>();
  const bool is_path = dialect.find('/') != std::string_view::npos || dialect.ends_with(".toml");
  const std::filesystem::path file =
      is_path ? std::filesystem::path(dialect) : data_directory() / "dialects" / (std::string(dialect) + ".toml");
  std::error_code ec;
  if (!dialect.empty() && std::filesystem::is_regular_file(file, ec)) {
    return std::make_unique<DescribedCodec>(load_dialect_description(file));
  }
  std::vector<std::string> shipped;
  for (const auto& f : shipped_dialect_files()) shipped.push_back(f.stem().string());
  throw RangeError(fmt::format("unknown translator dialect '{}'{}: known: checked, usb-iss, usb-i2c "
                               "(devantech = usb-iss); a dialect file, by path or by the name of one in {} ({})",
                               dialect, is_path ? " (no such file)" : "", (data_directory() / "dialects").string(),
                               shipped.empty() ? std::string("none there") : fmt::format("{}", fmt::join(shipped, ", "))));
}

std::string dialect_choices_text() {
  return fmt::format("translator dialect: checked (default, the toolkit's own), usb-iss (= devantech), usb-i2c, or a "
                     "dialect file: a PATH, or a NAME in {}/NAME.toml",
                     (data_directory() / "dialects").string());
}

}  // namespace dofbox
