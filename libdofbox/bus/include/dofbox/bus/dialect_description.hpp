#pragma once
// A translator dialect described as data (a TOML file, `--dialect FILE`), so that a
// teaching assistant who knows a box's framing describes it without writing C++.
// The file says, for one register transaction, which bytes go out and which come back:
//
//   name, description          what the dialect is called and whose it is
//   [line]                     baud, data_bits (8), parity ("none"), stop_bits (1, 2)
//   [address]                  the address byte: (address << shift) | read_bit / write_bit
//   [register] bytes           1, or 2 (high byte first, 0x00 then the register)
//   [length] offset            the length byte is n + offset (n = data bytes)
//   [checksum]                 kind none | crc8 | sum8 | xor8, polynomial, init, xor_out,
//                              skip (leading bytes of a frame left out),
//                              reply_covers_request (a reply's checksum runs on from
//                              the request's bytes, so it cannot answer another request)
//   [request] write, read      the frames, tokens separated by spaces: a hex byte
//                              ("55"), address, register, length, data, checksum
//   [reply] write, read        the replies: status, data, checksum, hex bytes
//   [status]                   ack, nack, absent (bytes), ack_any_nonzero, refused_fill
//   [probe] (optional)         request tokens and reply_bytes of an address-only test
//   [[open]] (optional)        the open-time handshake: name, send (hex), expect (hex
//                              with ?? for any byte), answer (what the simulator says)
//
// A checksum token is computed over every byte of its frame before it that is not
// itself a checksum (after `skip`), so "55 address register length checksum data
// checksum" guards the header, then header + data. The format, the shipped files
// (data/dialects/: checked, usb-iss, usb-i2c) and a worked example: docs/protocol.md,
// "Describing a translator in a file".
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "dofbox/bus/translator_codec.hpp"

namespace dofbox {

/// One element of a frame template.
struct FrameToken {
  enum class Kind { byte, address, reg, length, data, checksum, status };
  Kind kind{Kind::byte};
  std::uint8_t value{};  ///< Kind::byte: the byte
  bool operator==(const FrameToken&) const = default;
};

enum class ChecksumKind { none, crc8, sum8, xor8 };

struct ChecksumRule {
  ChecksumKind kind{ChecksumKind::none};
  std::uint8_t polynomial{0x07};  ///< crc8: not reflected, MSB first
  std::uint8_t init{0x00};
  std::uint8_t xor_out{0x00};
  std::size_t skip{0};            ///< leading bytes of each frame not covered
  bool reply_covers_request{false};
  /// The checksum of `bytes`, continuing from `state` (the value before xor_out).
  std::uint8_t update(std::uint8_t state, std::span<const std::uint8_t> bytes) const;
  std::uint8_t finish(std::uint8_t state) const { return static_cast<std::uint8_t>(state ^ xor_out); }
};

/// A step of the open-time handshake.
struct HandshakeStep {
  std::string name;                        ///< "ISS_VERSION"
  std::vector<std::uint8_t> send;          ///< 5A 01
  std::vector<std::optional<std::uint8_t>> expect;  ///< 07 ?? ?? (nullopt: any byte)
  std::vector<std::uint8_t> answer;        ///< the simulated device's reply (?? as 00 by default)
};

struct DialectDescription {
  std::string name;
  std::string description;
  std::string file;  ///< where it was read from ("" when built in code)
  SerialFormat line{};
  unsigned address_shift{1};
  std::uint8_t read_bit{0x01};
  std::uint8_t write_bit{0x00};
  unsigned register_bytes{1};
  int length_offset{0};
  ChecksumRule checksum{};
  std::vector<FrameToken> write_request, read_request, write_reply, read_reply;
  std::uint8_t status_ack{0x01};
  bool ack_any_nonzero{false};  ///< any byte but `nack` is an ACK (Devantech)
  std::uint8_t status_nack{0x00};
  std::optional<std::uint8_t> status_absent;
  std::uint8_t refused_fill{0x00};  ///< the data bytes of a refused read
  std::vector<FrameToken> probe_request;  ///< empty: no probe
  std::size_t probe_reply_bytes{1};
  std::vector<HandshakeStep> handshake;
};

/// Reads a dialect file. Throws DataError naming file:line and the key for anything
/// missing, unknown or inconsistent (a template without the address, a checksum token
/// with kind none, a write frame without data, ...).
DialectDescription load_dialect_description(const std::filesystem::path& path);
/// The same from text (tests, fuzzing); `name` is used in messages.
DialectDescription parse_dialect_description(std::string_view text, const std::string& name);

/// The codec of a described dialect: PC side and device side (the simulator), as the
/// built-in codecs.
class DescribedCodec final : public TranslatorCodec {
 public:
  explicit DescribedCodec(DialectDescription description);
  const DialectDescription* description() const override { return &d_; }

  std::string_view name() const override { return d_.name; }
  bool detects_corruption() const override { return d_.checksum.kind != ChecksumKind::none; }
  SerialFormat serial_format() const override { return d_.line; }
  bool has_probe() const override { return !d_.probe_request.empty(); }
  std::vector<std::uint8_t> encode_probe(std::uint8_t address) const override;
  std::size_t probe_reply_size() const override { return d_.probe_reply_bytes; }
  bool decode_probe(std::uint8_t address, std::span<const std::uint8_t> reply) const override;

  std::vector<std::uint8_t> encode_request(const I2cRequest& request) const override;
  std::size_t request_size(const I2cRequest& request) const override;
  std::size_t reply_size(const I2cRequest& request) const override;
  I2cReply decode_reply(const I2cRequest& request, std::span<const std::uint8_t> reply) const override;
  RequestParse parse_request(std::span<const std::uint8_t> buffer) const override;
  std::vector<std::uint8_t> encode_reply(const I2cRequest& request, const I2cReply& reply) const override;

 private:
  DialectDescription d_;
};

/// The shipped dialect files (data/dialects/*.toml), sorted by name.
std::vector<std::filesystem::path> shipped_dialect_files();

}  // namespace dofbox
