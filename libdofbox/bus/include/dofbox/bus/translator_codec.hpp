#pragma once
// Transaction-level codec of the I2C-RS232 translator: turns one I2C register
// transaction (address, register, n bytes) into the bytes sent on the serial port and
// decodes the translator's reply. The dialect is a seam: exercises talk to
// `TranslatorCodec`, and another translator (the lab's own) is one more subclass.
// Frames byte by byte with worked examples: docs/protocol.md.
//
//   UsbIssCodec    - the Devantech USB-ISS ("usb-iss"; "devantech" is an alias): its
//                    I2C_AD1 (0x55) frames for register transactions, plus, device
//                    side, every I2C-mode and setup command of its specification
//                    (adapter commands: devantech_adapter.hpp). Cannot detect a
//                    corrupted byte nor tell NACK from absent.
//   UsbI2cCodec    - the Devantech USB-I2C ("usb-i2c"): the same I2C_AD1 frames at
//                    its fixed 19200 baud 8N2, plus its own commands.
//   CheckedCodec   - default: the same framing plus a status byte in read replies and a
//                    CRC-8/SMBUS over every request and every reply, the reply's CRC
//                    chained to its request's, so NACK, absent module, corruption and
//                    stale replies are all told apart. The toolkit's own dialect.
//   DescribedCodec - a dialect described in a TOML file (dialect_description.hpp;
//                    data/dialects/ holds the three above as files, byte for byte).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace dofbox {

/// Devantech "I2C_AD1": read/write 1..n bytes of a device with a 1-byte register address.
inline constexpr std::uint8_t kI2cAd1Command = 0x55;
/// Largest payload of one transaction (Devantech's buffer limit is 60 data bytes).
inline constexpr std::size_t kMaxTransactionBytes = 60;
/// Largest 7-bit I2C address.
inline constexpr std::uint8_t kMaxI2cAddress = 0x7f;

enum class I2cDirection : std::uint8_t { write, read };

/// Outcome of a transaction on the I2C bus.
enum class I2cStatus : std::uint8_t {
  ack,     ///< every byte acknowledged
  nack,    ///< the module acknowledged its address but refused a register/data byte
  absent,  ///< nobody acknowledged the address (module missing, unpowered, wrong address)
};
std::string_view to_string(I2cStatus status);

/// One register transaction. Build with `I2cRequest::write` / `I2cRequest::read`.
struct I2cRequest {
  I2cDirection direction{I2cDirection::write};
  std::uint8_t address{};          ///< 7-bit I2C address, 0x00..0x7f
  std::uint8_t reg{};              ///< register (the module's internal address)
  std::size_t length{};            ///< bytes written or read, 1..kMaxTransactionBytes
  std::vector<std::uint8_t> data;  ///< payload of a write (size == length); empty for reads

  static I2cRequest write(std::uint8_t address, std::uint8_t reg,
                          std::span<const std::uint8_t> data);
  static I2cRequest read(std::uint8_t address, std::uint8_t reg, std::size_t length);
  bool operator==(const I2cRequest&) const = default;
};

/// Decoded reply: the bus status and, for an acknowledged read, `length` data bytes.
struct I2cReply {
  I2cStatus status{I2cStatus::ack};
  std::vector<std::uint8_t> data;
  bool operator==(const I2cReply&) const = default;
};

/// Result of looking for a request frame at the start of a device-side buffer.
struct RequestParse {
  enum class Kind {
    incomplete,  ///< a valid frame may start here: wait for more bytes
    frame,       ///< `request` was decoded from the first `consumed` bytes
    garbage,     ///< no valid frame starts here: drop `consumed` bytes and look again
    adapter_command,  ///< `command` (the first `consumed` bytes) is a complete command
                      ///< of the adapter itself, not a register transaction (usb-iss,
                      ///< usb-i2c: ISS_VERSION, I2C_TEST, I2C_SGL, ...)
  };
  Kind kind{Kind::incomplete};
  std::size_t consumed{};
  I2cRequest request;
  bool crc_failed{false};  ///< garbage because a complete frame failed its check
  std::vector<std::uint8_t> command;  ///< adapter_command: its bytes
};

/// Serial line settings a dialect's device needs (8 data bits, no parity).
struct SerialFormat {
  unsigned baud{115200};
  int stop_bits{1};
  bool operator==(const SerialFormat&) const = default;
};

struct DialectDescription;

/// A translator dialect. Stateless; one object may serve many ports and threads.
class TranslatorCodec {
 public:
  virtual ~TranslatorCodec() = default;

  /// The file a described dialect was read from (its open-time handshake, its
  /// simulated answers); nullptr for the dialects built in code.
  virtual const DialectDescription* description() const { return nullptr; }

  virtual std::string_view name() const = 0;
  /// Whether a corrupted byte in a reply is always reported as a ProtocolError.
  virtual bool detects_corruption() const = 0;
  /// The serial settings of the device (default 115200 8N1).
  virtual SerialFormat serial_format() const { return {}; }

  // --- device probe (USB-ISS I2C_TEST); absent by default ---
  /// Whether the dialect has a command that only tests an address for an ACK.
  virtual bool has_probe() const { return false; }
  /// Its request frame for `address` (throws Error when !has_probe()).
  virtual std::vector<std::uint8_t> encode_probe(std::uint8_t address) const;
  /// Size of its reply.
  virtual std::size_t probe_reply_size() const { return 1; }
  /// Decodes its reply: true when the address was acknowledged.
  virtual bool decode_probe(std::uint8_t address, std::span<const std::uint8_t> reply) const;

  // --- PC side ---
  /// The request frame. Throws RangeError for an address > 0x7f, a length of 0 or
  /// more than kMaxTransactionBytes, or a write whose data size differs from length.
  virtual std::vector<std::uint8_t> encode_request(const I2cRequest& request) const = 0;
  /// Size of the frame encode_request returns.
  virtual std::size_t request_size(const I2cRequest& request) const = 0;
  /// Exact size of the reply the translator sends (fixed for a given request).
  virtual std::size_t reply_size(const I2cRequest& request) const = 0;
  /// Decodes a reply of exactly reply_size bytes. Throws ProtocolError (naming module
  /// and register, not the port) for a wrong size, a bad CRC or an unknown status.
  virtual I2cReply decode_reply(const I2cRequest& request,
                                std::span<const std::uint8_t> reply) const = 0;

  // --- translator (device) side ---
  /// Looks for a request frame at the start of `buffer` (bytes as received).
  virtual RequestParse parse_request(std::span<const std::uint8_t> buffer) const = 0;
  /// The reply frame of `request` (for reads on ack, reply.data holds `length` bytes).
  virtual std::vector<std::uint8_t> encode_reply(const I2cRequest& request,
                                                 const I2cReply& reply) const = 0;
};

/// Plain Devantech I2C_AD1 frames (the register transactions of both adapters):
///   write: 55 (addr<<1) reg n d0..dn-1  ->  1 status byte (nonzero = ACK, 0 = NACK)
///   read:  55 (addr<<1)|1 reg n         ->  n data bytes (no status)
/// usb_iss_i2c_tech.htm, "Writing to I2C devices with a 1 byte internal address
/// register": "This returned byte will be 0x00 (zero) if the write command failed and
/// non-zero if the write succeeded"; n at most 60 ("so as not to overflow the USB-ISS's
/// internal buffer"). A NACKed read returns n bytes of 0xff (usb_iss_boot.htm,
/// firmware 3: "It now returns 0xFF's in the buffer as the original USB-I2C module
/// did"): indistinguishable from data. Corruption is undetectable. A NACKed write
/// decodes as I2cStatus::nack. Device side this base class parses I2C_AD1 only.
class DevantechCodec : public TranslatorCodec {
 public:
  std::string_view name() const override { return "devantech-ad1"; }
  bool detects_corruption() const override { return false; }
  std::vector<std::uint8_t> encode_request(const I2cRequest& request) const override;
  std::size_t request_size(const I2cRequest& request) const override;
  std::size_t reply_size(const I2cRequest& request) const override;
  I2cReply decode_reply(const I2cRequest& request,
                        std::span<const std::uint8_t> reply) const override;
  RequestParse parse_request(std::span<const std::uint8_t> buffer) const override;
  std::vector<std::uint8_t> encode_reply(const I2cRequest& request,
                                         const I2cReply& reply) const override;
};

/// The Devantech USB-ISS (dialect "usb-iss", alias "devantech"): I2C_AD1 frames as
/// above; the serial settings are not used by the device ("These settings are not
/// actually used because we have a full 12Mbits USB connection", usb_iss_tech.htm), so
/// 115200 8N1 is kept. Probe: I2C_TEST 58 (addr<<1) -> 1 byte, "zero if no device is
/// detected or non-zero if the device was detected" (usb_iss_i2c_tech.htm, firmware 5
/// and later: the client uses it only when ISS_VERSION reported firmware >= 5).
/// Device side: also parses the adapter commands (RequestParse::Kind::adapter_command)
/// with the lengths usb_iss_tech.htm and usb_iss_i2c_tech.htm give.
class UsbIssCodec final : public DevantechCodec {
 public:
  std::string_view name() const override { return "usb-iss"; }
  bool has_probe() const override { return true; }
  std::vector<std::uint8_t> encode_probe(std::uint8_t address) const override;
  bool decode_probe(std::uint8_t address, std::span<const std::uint8_t> reply) const override;
  RequestParse parse_request(std::span<const std::uint8_t> buffer) const override;
};

/// The Devantech USB-I2C (dialect "usb-i2c"): I2C_AD1 frames as above at the device's
/// fixed serial settings, "19200 baud, 8 data bits, no parity and two stop bits"
/// (usb_i2c_tech.htm, "Which COM port?"). No probe command. Device side also parses
/// I2C_SGL (0x53), I2C_MUL (0x54), I2C_AD2 (0x56) and its own 4-byte commands
/// 5A cmd d1 d2 (RequestParse::Kind::adapter_command).
class UsbI2cCodec final : public DevantechCodec {
 public:
  std::string_view name() const override { return "usb-i2c"; }
  SerialFormat serial_format() const override { return {19200, 2}; }
  RequestParse parse_request(std::span<const std::uint8_t> buffer) const override;
};

/// Status byte values of the checked dialect (all nonzero: an all-zero reply is invalid).
inline constexpr std::uint8_t kCheckedStatusAck = 0x01;
inline constexpr std::uint8_t kCheckedStatusNack = 0x02;
inline constexpr std::uint8_t kCheckedStatusAbsent = 0x03;

/// Checked dialect (default):
///   write: 55 (addr<<1) reg n H d0..dn-1 C  ->  S R          (2-byte write: 8 out, 2 back)
///   read:  55 (addr<<1)|1 reg n H           ->  S d0..dn-1 R (2-byte read: 5 out, 4 back)
/// H = CRC-8/SMBUS of the 4 header bytes (guards the length-defining R/W bit and n);
/// C = CRC-8/SMBUS of header + data (H skipped). R = CRC-8/SMBUS of the reply bytes
/// before it, started from the request's last CRC (C, or H for a read): the CRC of
/// header + data + reply body, so a reply to another request fails its check.
/// S: 01 ACK, 02 NACK, 03 absent; read data are 00 unless S = ACK.
class CheckedCodec final : public TranslatorCodec {
 public:
  std::string_view name() const override { return "checked"; }
  bool detects_corruption() const override { return true; }
  std::vector<std::uint8_t> encode_request(const I2cRequest& request) const override;
  std::size_t request_size(const I2cRequest& request) const override;
  std::size_t reply_size(const I2cRequest& request) const override;
  I2cReply decode_reply(const I2cRequest& request,
                        std::span<const std::uint8_t> reply) const override;
  RequestParse parse_request(std::span<const std::uint8_t> buffer) const override;
  std::vector<std::uint8_t> encode_reply(const I2cRequest& request,
                                         const I2cReply& reply) const override;
};

/// CRC-8/SMBUS (the SMBus PEC): polynomial x^8+x^2+x+1 (0x07), no reflection, no final
/// xor, check value crc8("123456789") = 0xf4. `init` continues an earlier CRC.
std::uint8_t crc8(std::span<const std::uint8_t> bytes, std::uint8_t init = 0x00);

/// The dialects built in code: checked, usb-iss, usb-i2c, devantech (an alias of usb-iss).
const std::vector<std::string>& known_dialects();

/// The built-in "checked", "usb-iss" (alias "devantech") or "usb-i2c"; else a dialect
/// file: a path (with a '/' or ending in .toml), or the name of a shipped file
/// (data/dialects/NAME.toml). Throws RangeError naming the known dialects and the
/// shipped files for anything else, DataError for a file that does not read.
std::unique_ptr<TranslatorCodec> make_codec(std::string_view dialect);

/// One line for --help: "checked (default), usb-iss (= devantech), usb-i2c, or a
/// dialect file (data/dialects/*.toml: NAME or PATH)".
std::string dialect_choices_text();

}  // namespace dofbox
