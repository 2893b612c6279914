#include "dofbox/bus/dialect_description.hpp"

#include <algorithm>
#include <cctype>
#include <sstream>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "dofbox/base/data_file.hpp"
#include "dofbox/base/errors.hpp"
#include "dofbox/base/install_paths.hpp"
#include "dofbox/bus/bus_errors.hpp"

namespace dofbox {

std::uint8_t ChecksumRule::update(std::uint8_t state, std::span<const std::uint8_t> bytes) const {
  for (std::uint8_t b : bytes) {
    switch (kind) {
      case ChecksumKind::none: break;
      case ChecksumKind::sum8: state = static_cast<std::uint8_t>(state + b); break;
      case ChecksumKind::xor8: state = static_cast<std::uint8_t>(state ^ b); break;
      case ChecksumKind::crc8:
        state = static_cast<std::uint8_t>(state ^ b);
        for (int bit = 0; bit < 8; ++bit) {
          state = static_cast<std::uint8_t>((state & 0x80) ? (state << 1) ^ polynomial : state << 1);
        }
        break;
    }
  }
  return state;
}

namespace {

using Kind = FrameToken::Kind;

std::optional<std::uint8_t> hex_byte(std::string_view text) {
  if (text.starts_with("0x") || text.starts_with("0X")) text.remove_prefix(2);
  if (text.empty() || text.size() > 2) return std::nullopt;
  unsigned value = 0;
  for (char c : text) {
    const int digit = std::isdigit(static_cast<unsigned char>(c)) ? c - '0'
                      : (c >= 'a' && c <= 'f')                     ? c - 'a' + 10
                      : (c >= 'A' && c <= 'F')                     ? c - 'A' + 10
                                                                   : -1;
    if (digit < 0) return std::nullopt;
    value = value * 16 + static_cast<unsigned>(digit);
  }
  return static_cast<std::uint8_t>(value);
}

std::vector<std::string> words(std::string_view text) {
  std::istringstream in{std::string(text)};
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

std::vector<FrameToken> frame_tokens(DataTable& table, std::string_view key) {
  const std::string text = table.string(key);
  std::vector<FrameToken> out;
  for (const std::string& w : words(text)) {
    if (w == "address") out.push_back({Kind::address, 0});
    else if (w == "register") out.push_back({Kind::reg, 0});
    else if (w == "length") out.push_back({Kind::length, 0});
    else if (w == "data") out.push_back({Kind::data, 0});
    else if (w == "checksum") out.push_back({Kind::checksum, 0});
    else if (w == "status") out.push_back({Kind::status, 0});
    else if (const auto b = hex_byte(w)) out.push_back({Kind::byte, *b});
    else {
      throw DataError(fmt::format("{}'{}' is neither a hex byte (55, 0x55) nor one of address, register, length, "
                                  "data, checksum, status",
                                  table.where(key), w));
    }
  }
  if (out.empty()) throw DataError(fmt::format("{}an empty frame", table.where(key)));
  return out;
}

std::vector<std::uint8_t> hex_bytes(DataTable& table, std::string_view key) {
  std::vector<std::uint8_t> out;
  for (const std::string& w : words(table.string(key))) {
    const auto b = hex_byte(w);
    if (!b) throw DataError(fmt::format("{}'{}' is not a hex byte (5A, 0x5A)", table.where(key), w));
    out.push_back(*b);
  }
  if (out.empty()) throw DataError(fmt::format("{}no bytes", table.where(key)));
  return out;
}

std::vector<std::optional<std::uint8_t>> hex_pattern(DataTable& table, std::string_view key) {
  std::vector<std::optional<std::uint8_t>> out;
  for (const std::string& w : words(table.string(key))) {
    if (w == "??") {
      out.emplace_back(std::nullopt);
      continue;
    }
    const auto b = hex_byte(w);
    if (!b) throw DataError(fmt::format("{}'{}' is neither a hex byte nor ?? (any byte)", table.where(key), w));
    out.emplace_back(*b);
  }
  if (out.empty()) throw DataError(fmt::format("{}no bytes expected", table.where(key)));
  return out;
}

std::size_t count(const std::vector<FrameToken>& t, Kind kind) {
  return static_cast<std::size_t>(std::count_if(t.begin(), t.end(), [kind](const FrameToken& x) { return x.kind == kind; }));
}

void require_tokens(const DataTable& table, std::string_view key, const std::vector<FrameToken>& t,
                    std::initializer_list<std::pair<Kind, std::size_t>> exactly, std::initializer_list<Kind> never) {
  static constexpr const char* kNames[] = {"a byte", "address", "register", "length", "data", "checksum", "status"};
  for (const auto& [kind, n] : exactly) {
    if (count(t, kind) != n) {
      throw DataError(fmt::format("{}this frame needs '{}' exactly {} time{}", table.where(key),
                                  kNames[static_cast<int>(kind)], n, n == 1 ? "" : "s"));
    }
  }
  for (Kind kind : never) {
    if (count(t, kind) != 0) {
      throw DataError(fmt::format("{}'{}' has no place in this frame", table.where(key), kNames[static_cast<int>(kind)]));
    }
  }
}

DialectDescription read_description(DataFile& file, const std::string& name) {
  DataTable root = file.root();
  DialectDescription d;
  d.file = name;
  d.name = root.string("name");
  if (d.name.empty() || d.name.find_first_of(" \t/") != std::string::npos) {
    throw DataError(fmt::format("{}the name must be one word without '/' (got '{}')", root.where("name"), d.name));
  }
  d.description = root.string("description");

  DataTable line = root.table("line");
  d.line.baud = static_cast<unsigned>(line.integer("baud", 300, 4000000));
  if (line.integer("data_bits", 8, 8) != 8) throw DataError(line.where("data_bits") + "only 8 data bits");
  if (const std::string parity = line.string("parity"); parity != "none") {
    throw DataError(fmt::format("{}parity '{}': only \"none\" is supported", line.where("parity"), parity));
  }
  d.line.stop_bits = static_cast<int>(line.integer("stop_bits", 1, 2));
  line.finish();

  DataTable address = root.table("address");
  d.address_shift = static_cast<unsigned>(address.integer("shift", 0, 1));
  d.read_bit = static_cast<std::uint8_t>(address.integer("read_bit", 0, 255));
  d.write_bit = static_cast<std::uint8_t>(address.integer("write_bit", 0, 255));
  address.finish();
  const std::uint8_t address_bits = d.address_shift == 1 ? 0xFE : 0x7F;
  if (((d.read_bit | d.write_bit) & address_bits) != 0) {
    throw DataError(fmt::format("{}read_bit 0x{:02X} / write_bit 0x{:02X} overlap the address bits 0x{:02X}",
                                address.where("read_bit"), d.read_bit, d.write_bit, address_bits));
  }

  if (root.has("register")) {
    DataTable reg = root.table("register");
    d.register_bytes = static_cast<unsigned>(reg.integer("bytes", 1, 2));
    reg.finish();
  }
  if (root.has("length")) {
    DataTable length = root.table("length");
    d.length_offset = static_cast<int>(length.integer("offset", -1, 195));
    length.finish();
  }

  DataTable checksum = root.table("checksum");
  const std::string kind = checksum.string("kind");
  if (kind == "none") d.checksum.kind = ChecksumKind::none;
  else if (kind == "crc8") d.checksum.kind = ChecksumKind::crc8;
  else if (kind == "sum8") d.checksum.kind = ChecksumKind::sum8;
  else if (kind == "xor8") d.checksum.kind = ChecksumKind::xor8;
  else throw DataError(fmt::format("{}kind '{}': one of none, crc8, sum8, xor8", checksum.where("kind"), kind));
  if (d.checksum.kind == ChecksumKind::crc8) {
    d.checksum.polynomial = static_cast<std::uint8_t>(checksum.integer("polynomial", 1, 255));
  }
  if (d.checksum.kind != ChecksumKind::none) {
    d.checksum.init = static_cast<std::uint8_t>(checksum.integer("init", 0, 255));
    if (checksum.has("xor_out")) d.checksum.xor_out = static_cast<std::uint8_t>(checksum.integer("xor_out", 0, 255));
    if (checksum.has("skip")) d.checksum.skip = static_cast<std::size_t>(checksum.integer("skip", 0, 8));
    d.checksum.reply_covers_request = checksum.boolean("reply_covers_request");
  }
  checksum.finish();

  DataTable request = root.table("request");
  d.write_request = frame_tokens(request, "write");
  d.read_request = frame_tokens(request, "read");
  require_tokens(request, "write", d.write_request, {{Kind::address, 1}, {Kind::reg, 1}, {Kind::length, 1}, {Kind::data, 1}},
                 {Kind::status});
  require_tokens(request, "read", d.read_request, {{Kind::address, 1}, {Kind::reg, 1}, {Kind::length, 1}, {Kind::data, 0}},
                 {Kind::status});
  // The device tells a read from a write by the first element where they differ: a
  // different byte, or the address with different read/write bits.
  std::size_t first_difference = 0;
  while (first_difference < d.write_request.size() && first_difference < d.read_request.size() &&
         d.write_request[first_difference] == d.read_request[first_difference] &&
         d.write_request[first_difference].kind == Kind::byte) {
    ++first_difference;
  }
  const auto at_difference = [&](const std::vector<FrameToken>& t) {
    return first_difference < t.size() ? t[first_difference] : FrameToken{Kind::status, 0};
  };
  const FrameToken w = at_difference(d.write_request), r = at_difference(d.read_request);
  const bool told_apart = (w.kind == Kind::byte && r.kind == Kind::byte && w.value != r.value) ||
                          (w.kind == Kind::address && r.kind == Kind::address && d.read_bit != d.write_bit);
  if (!told_apart) {
    throw DataError(fmt::format("{}a read and a write start alike: the device could not "
                                "tell them apart (give them a different command byte, or different address bits)",
                                request.where("read")));
  }
  request.finish();

  DataTable reply = root.table("reply");
  d.write_reply = frame_tokens(reply, "write");
  d.read_reply = frame_tokens(reply, "read");
  require_tokens(reply, "write", d.write_reply, {{Kind::data, 0}}, {Kind::address, Kind::reg, Kind::length});
  require_tokens(reply, "read", d.read_reply, {{Kind::data, 1}}, {Kind::address, Kind::reg, Kind::length});
  if (count(d.write_reply, Kind::status) > 1 || count(d.read_reply, Kind::status) > 1) {
    throw DataError(reply.where("write") + "at most one status byte per reply");
  }
  reply.finish();

  if (d.checksum.kind == ChecksumKind::none) {
    for (const auto* t : {&d.write_request, &d.read_request, &d.write_reply, &d.read_reply}) {
      if (count(*t, Kind::checksum) != 0) {
        throw DataError(checksum.where("kind") + "a frame has a checksum token, but the checksum kind is none");
      }
    }
  }

  const bool has_status = count(d.write_reply, Kind::status) + count(d.read_reply, Kind::status) > 0;
  if (has_status) {
    DataTable status = root.table("status");
    d.status_ack = static_cast<std::uint8_t>(status.integer("ack", 0, 255));
    d.status_nack = static_cast<std::uint8_t>(status.integer("nack", 0, 255));
    if (status.has("ack_any_nonzero")) d.ack_any_nonzero = status.boolean("ack_any_nonzero");
    if (status.has("absent")) d.status_absent = static_cast<std::uint8_t>(status.integer("absent", 0, 255));
    if (status.has("refused_fill")) d.refused_fill = static_cast<std::uint8_t>(status.integer("refused_fill", 0, 255));
    status.finish();
    if (d.status_ack == d.status_nack || (d.status_absent && (*d.status_absent == d.status_ack ||
                                                              *d.status_absent == d.status_nack))) {
      throw DataError(status.where("ack") + "ack, nack and absent must be different bytes");
    }
    if (d.ack_any_nonzero && d.status_nack != 0) {
      throw DataError(status.where("ack_any_nonzero") + "ack_any_nonzero needs nack = 0");
    }
  } else if (root.has("status")) {
    DataTable status = root.table("status");
    if (status.has("refused_fill")) d.refused_fill = static_cast<std::uint8_t>(status.integer("refused_fill", 0, 255));
    status.finish();
  }

  if (root.has("probe")) {
    DataTable probe = root.table("probe");
    d.probe_request = frame_tokens(probe, "request");
    require_tokens(probe, "request", d.probe_request, {{Kind::address, 1}},
                   {Kind::reg, Kind::length, Kind::data, Kind::checksum, Kind::status});
    d.probe_reply_bytes = static_cast<std::size_t>(probe.integer("reply_bytes", 1, 8));
    probe.finish();
  }

  for (DataTable& step : root.array_of_tables("open")) {
    HandshakeStep s;
    s.name = step.string("name");
    s.send = hex_bytes(step, "send");
    s.expect = hex_pattern(step, "expect");
    if (step.has("answer")) {
      s.answer = hex_bytes(step, "answer");
      if (s.answer.size() != s.expect.size()) {
        throw DataError(fmt::format("{}{} bytes, but expect has {}", step.where("answer"), s.answer.size(), s.expect.size()));
      }
    } else {
      for (const auto& b : s.expect) s.answer.push_back(b.value_or(0x00));
    }
    step.finish();
    d.handshake.push_back(std::move(s));
  }
  root.finish();
  return d;
}

// ------------------------------------------------------------------ frames

std::uint8_t address_byte(const DialectDescription& d, std::uint8_t address, I2cDirection dir) {
  return static_cast<std::uint8_t>((address << d.address_shift) |
                                   (dir == I2cDirection::read ? d.read_bit : d.write_bit));
}

void check_request_fields(const I2cRequest& request) {
  if (request.address > kMaxI2cAddress) {
    throw RangeError(fmt::format("I2C address 0x{:02x} is not a 7-bit address (max 0x{:02x})", request.address,
                                 kMaxI2cAddress));
  }
  if (request.length == 0 || request.length > kMaxTransactionBytes) {
    throw RangeError(fmt::format("module 0x{:02x} register 0x{:02x}: transaction length {} outside 1..{}",
                                 request.address, request.reg, request.length, kMaxTransactionBytes));
  }
  if (request.direction == I2cDirection::write && request.data.size() != request.length) {
    throw RangeError(fmt::format("module 0x{:02x} register 0x{:02x}: write of length {} carries {} data bytes",
                                 request.address, request.reg, request.length, request.data.size()));
  }
  if (request.direction == I2cDirection::read && !request.data.empty()) {
    throw RangeError(
        fmt::format("module 0x{:02x} register 0x{:02x}: a read carries no data", request.address, request.reg));
  }
}

/// Builds a frame from its template. `covered` collects the bytes the checksum covers
/// (it may hold the request's already: reply_covers_request).
struct FrameBuilder {
  const DialectDescription& d;
  std::vector<std::uint8_t> bytes;
  std::vector<std::uint8_t> covered;

  void put(std::uint8_t b) {
    if (bytes.size() >= d.checksum.skip) covered.push_back(b);
    bytes.push_back(b);
  }
  void put_checksum() { bytes.push_back(d.checksum.finish(d.checksum.update(d.checksum.init, covered))); }
};

std::vector<std::uint8_t> build_request(const DialectDescription& d, const std::vector<FrameToken>& tokens,
                                        const I2cRequest& request, std::vector<std::uint8_t>* covered_out) {
  FrameBuilder f{d, {}, {}};
  for (const FrameToken& t : tokens) {
    switch (t.kind) {
      case Kind::byte: f.put(t.value); break;
      case Kind::address: f.put(address_byte(d, request.address, request.direction)); break;
      case Kind::reg:
        if (d.register_bytes == 2) f.put(0x00);
        f.put(request.reg);
        break;
      case Kind::length: f.put(static_cast<std::uint8_t>(static_cast<int>(request.length) + d.length_offset)); break;
      case Kind::data:
        for (std::uint8_t b : request.data) f.put(b);
        break;
      case Kind::checksum: f.put_checksum(); break;
      case Kind::status: break;  // refused at load
    }
  }
  if (covered_out) *covered_out = std::move(f.covered);
  return std::move(f.bytes);
}

std::size_t frame_size(const DialectDescription& d, const std::vector<FrameToken>& tokens, std::size_t n) {
  std::size_t size = 0;
  for (const FrameToken& t : tokens) size += t.kind == Kind::data ? n : t.kind == Kind::reg ? d.register_bytes : 1;
  return size;
}

std::string hex(std::span<const std::uint8_t> bytes) { return fmt::format("{:02x}", fmt::join(bytes, " ")); }

RequestParse garbage(bool crc_failed = false) {
  RequestParse out;
  out.kind = RequestParse::Kind::garbage;
  out.consumed = 1;
  out.crc_failed = crc_failed;
  return out;
}

enum class Match { frame, incomplete, mismatch, checksum_failed };

/// Device side: does `tokens` (a request of direction `dir`) start `buffer`?
Match match_request(const DialectDescription& d, const std::vector<FrameToken>& tokens, I2cDirection dir,
                    std::span<const std::uint8_t> buffer, I2cRequest& request, std::size_t& consumed) {
  request = I2cRequest{};
  request.direction = dir;
  std::vector<std::uint8_t> covered;
  std::size_t at = 0;
  auto take = [&](std::uint8_t& b) {
    if (at >= buffer.size()) return false;
    b = buffer[at];
    if (at >= d.checksum.skip) covered.push_back(b);
    ++at;
    return true;
  };
  const std::uint8_t bit = dir == I2cDirection::read ? d.read_bit : d.write_bit;
  const std::uint8_t bits_mask = static_cast<std::uint8_t>(d.read_bit | d.write_bit);
  for (const FrameToken& t : tokens) {
    std::uint8_t b = 0;
    switch (t.kind) {
      case Kind::byte:
        if (!take(b)) return Match::incomplete;
        if (b != t.value) return Match::mismatch;
        break;
      case Kind::address:
        if (!take(b)) return Match::incomplete;
        if ((b & bits_mask) != bit) return Match::mismatch;
        request.address = static_cast<std::uint8_t>((b & ~bits_mask & 0xFF) >> d.address_shift);
        if (request.address > kMaxI2cAddress) return Match::mismatch;
        break;
      case Kind::reg:
        if (d.register_bytes == 2) {
          if (!take(b)) return Match::incomplete;
          if (b != 0x00) return Match::mismatch;
        }
        if (!take(b)) return Match::incomplete;
        request.reg = b;
        break;
      case Kind::length: {
        if (!take(b)) return Match::incomplete;
        const int n = static_cast<int>(b) - d.length_offset;
        if (n < 1 || n > static_cast<int>(kMaxTransactionBytes)) return Match::mismatch;
        request.length = static_cast<std::size_t>(n);
        break;
      }
      case Kind::data:
        for (std::size_t i = 0; i < request.length; ++i) {
          if (!take(b)) return Match::incomplete;
          request.data.push_back(b);
        }
        break;
      case Kind::checksum: {
        if (at >= buffer.size()) return Match::incomplete;
        const std::uint8_t expected = d.checksum.finish(d.checksum.update(d.checksum.init, covered));
        if (buffer[at++] != expected) return Match::checksum_failed;
        break;
      }
      case Kind::status: break;
    }
  }
  consumed = at;
  return Match::frame;
}

bool starts_with(std::span<const std::uint8_t> buffer, std::span<const std::uint8_t> prefix, bool& partial) {
  const std::size_t n = std::min(buffer.size(), prefix.size());
  if (!std::equal(prefix.begin(), prefix.begin() + static_cast<std::ptrdiff_t>(n), buffer.begin())) return false;
  partial = n < prefix.size();
  return true;
}

}  // namespace

DialectDescription load_dialect_description(const std::filesystem::path& path) {
  DataFile file(path);
  return read_description(file, path.string());
}

DialectDescription parse_dialect_description(std::string_view text, const std::string& name) {
  DataFile file(text, name);
  return read_description(file, name);
}

DescribedCodec::DescribedCodec(DialectDescription description) : d_(std::move(description)) {}

std::vector<std::uint8_t> DescribedCodec::encode_probe(std::uint8_t address) const {
  if (d_.probe_request.empty()) return TranslatorCodec::encode_probe(address);
  if (address > kMaxI2cAddress) {
    throw RangeError(fmt::format("I2C address 0x{:02x} is not a 7-bit address (max 0x{:02x})", address, kMaxI2cAddress));
  }
  std::vector<std::uint8_t> out;
  for (const FrameToken& t : d_.probe_request) {
    out.push_back(t.kind == Kind::address ? address_byte(d_, address, I2cDirection::write) : t.value);
  }
  return out;
}

bool DescribedCodec::decode_probe(std::uint8_t address, std::span<const std::uint8_t> reply) const {
  if (d_.probe_request.empty()) return TranslatorCodec::decode_probe(address, reply);
  if (reply.size() != d_.probe_reply_bytes) {
    throw ProtocolError(BusLocation{{}, address, {}}, fmt::format("probe reply of {} bytes, expected {}", reply.size(),
                                                                  d_.probe_reply_bytes));
  }
  return reply[0] != 0;
}

std::vector<std::uint8_t> DescribedCodec::encode_request(const I2cRequest& request) const {
  check_request_fields(request);
  return build_request(d_, request.direction == I2cDirection::write ? d_.write_request : d_.read_request, request,
                       nullptr);
}

std::size_t DescribedCodec::request_size(const I2cRequest& request) const {
  const bool write = request.direction == I2cDirection::write;
  return frame_size(d_, write ? d_.write_request : d_.read_request, write ? request.length : 0);
}

std::size_t DescribedCodec::reply_size(const I2cRequest& request) const {
  const bool write = request.direction == I2cDirection::write;
  return frame_size(d_, write ? d_.write_reply : d_.read_reply, write ? 0 : request.length);
}

I2cReply DescribedCodec::decode_reply(const I2cRequest& request, std::span<const std::uint8_t> reply) const {
  const BusLocation where{{}, request.address, request.reg};
  const std::size_t expected_size = reply_size(request);
  if (reply.size() != expected_size) {
    throw ProtocolError(where, fmt::format("reply of {} bytes, expected {}", reply.size(), expected_size));
  }
  const bool write = request.direction == I2cDirection::write;
  const std::vector<FrameToken>& tokens = write ? d_.write_reply : d_.read_reply;
  // The checksums first: a corrupted reply is never read for its status or data.
  std::vector<std::uint8_t> covered;
  if (d_.checksum.reply_covers_request) {
    (void)build_request(d_, write ? d_.write_request : d_.read_request, request, &covered);
  }
  std::size_t at = 0;
  std::size_t status_at = SIZE_MAX, data_at = SIZE_MAX;
  for (const FrameToken& t : tokens) {
    if (t.kind == Kind::checksum) {
      const std::uint8_t expected = d_.checksum.finish(d_.checksum.update(d_.checksum.init, covered));
      if (reply[at] != expected) {
        throw ProtocolError(where, fmt::format("reply checksum 0x{:02x}, expected 0x{:02x}: corrupted reply or a "
                                               "reply to another request ({})",
                                               reply[at], expected, hex(reply)));
      }
      ++at;
      continue;
    }
    const std::size_t n = t.kind == Kind::data ? request.length : 1;
    if (t.kind == Kind::status) status_at = at;
    if (t.kind == Kind::data) data_at = at;
    for (std::size_t i = 0; i < n; ++i, ++at) {
      if (at >= d_.checksum.skip) covered.push_back(reply[at]);
    }
  }
  at = 0;
  for (const FrameToken& t : tokens) {
    if (t.kind == Kind::byte && reply[at] != t.value) {
      throw ProtocolError(where, fmt::format("reply byte {} is 0x{:02x}, the dialect {} has 0x{:02x} there ({})", at,
                                             reply[at], d_.name, t.value, hex(reply)));
    }
    at += t.kind == Kind::data ? request.length : 1;
  }
  I2cReply out;
  if (status_at != SIZE_MAX) {
    const std::uint8_t s = reply[status_at];
    if (d_.status_absent && s == *d_.status_absent) out.status = I2cStatus::absent;
    else if (s == d_.status_nack) out.status = I2cStatus::nack;
    else if (s == d_.status_ack || d_.ack_any_nonzero) out.status = I2cStatus::ack;
    else throw ProtocolError(where, fmt::format("unknown reply status 0x{:02x}", s));
  }
  if (!write && out.status == I2cStatus::ack) {
    out.data.assign(reply.begin() + static_cast<std::ptrdiff_t>(data_at),
                    reply.begin() + static_cast<std::ptrdiff_t>(data_at + request.length));
  }
  return out;
}

RequestParse DescribedCodec::parse_request(std::span<const std::uint8_t> buffer) const {
  RequestParse out;
  if (buffer.empty()) return out;
  // The handshake's commands and the probe: the adapter's own, answered by the device.
  for (const HandshakeStep& s : d_.handshake) {
    bool partial = false;
    if (starts_with(buffer, s.send, partial)) {
      if (partial) return out;
      out.kind = RequestParse::Kind::adapter_command;
      out.consumed = s.send.size();
      out.command.assign(s.send.begin(), s.send.end());
      return out;
    }
  }
  if (!d_.probe_request.empty()) {
    bool matches = true;
    std::size_t i = 0;
    for (; i < d_.probe_request.size() && i < buffer.size(); ++i) {
      const FrameToken& t = d_.probe_request[i];
      if (t.kind == Kind::byte && buffer[i] != t.value) matches = false;
    }
    if (matches) {
      if (i < d_.probe_request.size()) return out;
      out.kind = RequestParse::Kind::adapter_command;
      out.consumed = i;
      out.command.assign(buffer.begin(), buffer.begin() + static_cast<std::ptrdiff_t>(i));
      return out;
    }
  }
  bool incomplete = false, checksum_failed = false;
  for (const I2cDirection dir : {I2cDirection::write, I2cDirection::read}) {
    std::size_t consumed = 0;
    const Match m = match_request(d_, dir == I2cDirection::write ? d_.write_request : d_.read_request, dir, buffer,
                                  out.request, consumed);
    if (m == Match::frame) {
      out.kind = RequestParse::Kind::frame;
      out.consumed = consumed;
      return out;
    }
    incomplete = incomplete || m == Match::incomplete;
    checksum_failed = checksum_failed || m == Match::checksum_failed;
  }
  if (incomplete) return RequestParse{};
  return garbage(checksum_failed);
}

std::vector<std::uint8_t> DescribedCodec::encode_reply(const I2cRequest& request, const I2cReply& reply) const {
  const bool write = request.direction == I2cDirection::write;
  FrameBuilder f{d_, {}, {}};
  if (d_.checksum.reply_covers_request) {
    (void)build_request(d_, write ? d_.write_request : d_.read_request, request, &f.covered);
  }
  for (const FrameToken& t : write ? d_.write_reply : d_.read_reply) {
    switch (t.kind) {
      case Kind::byte: f.put(t.value); break;
      case Kind::status:
        f.put(reply.status == I2cStatus::ack    ? d_.status_ack
              : reply.status == I2cStatus::nack ? d_.status_nack
                                                : d_.status_absent.value_or(d_.status_nack));
        break;
      case Kind::data:
        for (std::size_t i = 0; i < request.length; ++i) {
          const bool have = reply.status == I2cStatus::ack && i < reply.data.size();
          f.put(have ? reply.data[i] : d_.refused_fill);
        }
        break;
      case Kind::checksum: f.put_checksum(); break;
      default: break;
    }
  }
  return std::move(f.bytes);
}

std::vector<std::filesystem::path> shipped_dialect_files() {
  std::vector<std::filesystem::path> out;
  std::error_code ec;
  const std::filesystem::path folder = data_directory() / "dialects";
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    if (entry.path().extension() == ".toml") out.push_back(entry.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace dofbox
