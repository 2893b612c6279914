#pragma once
// Opening a Devantech adapter, PC side: what the toolkit sends once, right after the
// port is open and before the first register transaction, and how it reads the
// answers. Every byte comes from Devantech's technical pages (quoted in the .cpp and
// in docs/protocol.md, "The Devantech USB-ISS" / "The Devantech USB-I2C"):
//   usb_iss_tech.htm      USB-ISS overview, setup commands, operating modes
//   usb_iss_i2c_tech.htm  USB-ISS I2C commands (I2C_SGL .. I2C_TEST)
//   usb_iss_boot.htm      USB-ISS firmware history (I2C_TEST from firmware 5)
//   usb_i2c_tech.htm      USB-I2C (FTDI), its serial settings and commands
//
// usb-iss: ISS_VERSION 5A 01 -> 3 bytes: module id (always 7), firmware, mode. Then
//          ISS_MODE 5A 02 <I2C mode of the bus clock> <IO_TYPE> -> FF 00 (ACK) or
//          00 <reason> (NACK: 05 unknown command, 06 / 07 internal errors).
// usb-i2c: its revision command 5A 01 00 00 -> 1 byte, the firmware revision.
// checked: nothing (the toolkit's own dialect has no set-up command).
// a dialect file (dialect_description.hpp): its [[open]] steps, each answer checked
//          against its expect pattern.
// A wrong answer throws AdapterError naming what answered, with the bytes received:
// a USB-ISS answers the USB-I2C's revision command with its 3-byte ISS_VERSION reply,
// a USB-I2C waits for the 4 bytes of its own command and answers ISS_VERSION not at all
// (then the USB-I2C's revision command is tried, to name it).
#include <cstdint>
#include <string>
#include <vector>

#include "dofbox/bus/translator_codec.hpp"
#include "dofbox/bus/transport.hpp"

namespace dofbox {

// usb_iss_tech.htm, "Setup Commands": "The USB-ISS command (0x5A) is used for internal
// operations. The are three sub-commands".
inline constexpr std::uint8_t kIssCommand = 0x5A;
inline constexpr std::uint8_t kIssVersion = 0x01;   ///< "Returns 3 bytes, the module ID (7), firmware version ..., and the current operating mode"
inline constexpr std::uint8_t kIssMode = 0x02;      ///< "Sets operating mode, I2C/SPI/Serial etc."
inline constexpr std::uint8_t kIssGetSerial = 0x03; ///< "Returns the modules unique 8 byte USB serial number"
inline constexpr std::uint8_t kIssModuleId = 7;     ///< "The first is the Module ID, this will always be 7"
/// "This is initialized to 0x40 (I2C-S_100KHZ) on power up."
inline constexpr std::uint8_t kIssPowerUpMode = 0x40;
// Operating modes ("The full list is:").
inline constexpr std::uint8_t kIssModeIo = 0x00;
inline constexpr std::uint8_t kIssModeIoChange = 0x10;
inline constexpr std::uint8_t kIssModeI2cS20kHz = 0x20;
inline constexpr std::uint8_t kIssModeI2cS50kHz = 0x30;
inline constexpr std::uint8_t kIssModeI2cS100kHz = 0x40;
inline constexpr std::uint8_t kIssModeI2cS400kHz = 0x50;
inline constexpr std::uint8_t kIssModeI2cH100kHz = 0x60;
inline constexpr std::uint8_t kIssModeI2cH400kHz = 0x70;
inline constexpr std::uint8_t kIssModeI2cH1000kHz = 0x80;
inline constexpr std::uint8_t kIssModeSpi = 0x90;
inline constexpr std::uint8_t kIssModeSerial = 0x01;
// "Response Bytes": "The first byte is ACKnowledge (0xFF) or NotACKnowledge (0x00). If
// you get an ACK then the second byte will be just 0x00. If you get a NACK then the
// second byte will be the reason".
inline constexpr std::uint8_t kIssAck = 0xFF;
inline constexpr std::uint8_t kIssNack = 0x00;
inline constexpr std::uint8_t kIssErrorUnknownCommand = 0x05;
inline constexpr std::uint8_t kIssErrorInternal1 = 0x06;
inline constexpr std::uint8_t kIssErrorInternal2 = 0x07;
/// IO_TYPE of I/O1 and I/O2 in I2C mode: 2 bits per pin, "1 0 Digital Input"; the
/// toolkit leaves both pins as inputs (0b1010), their power-up state since firmware 7
/// (usb_iss_boot.htm). The page's own example uses 0x04 (I/O1 low, I/O2 high).
inline constexpr std::uint8_t kIssIoTypeInputs = 0x0A;
/// usb_iss_i2c_tech.htm: I2C_TEST "(V5 or later firmware only)".
inline constexpr int kIssFirstFirmwareWithI2cTest = 5;
// usb_iss_i2c_tech.htm, I2C commands.
inline constexpr std::uint8_t kI2cSglCommand = 0x53;
inline constexpr std::uint8_t kI2cAd0Command = 0x54;  ///< USB-I2C: I2C_MUL, reads only
inline constexpr std::uint8_t kI2cAd2Command = 0x56;
inline constexpr std::uint8_t kI2cTestCommand = 0x58;

// usb_i2c_tech.htm: "I2C_USB 0x5A A range of commands to the USB-I2C module", each 4
// bytes: 5A command data1 data2 ("0x5A 0x10 0x0E 0x00(unused)").
inline constexpr std::uint8_t kUsbI2cCommand = 0x5A;
inline constexpr std::uint8_t kUsbI2cRevision = 0x01;  ///< returns 1 byte, the firmware revision
inline constexpr std::uint8_t kUsbI2cSetPins = 0x10;   ///< returns the pin status byte
inline constexpr std::uint8_t kUsbI2cGetPins = 0x11;   ///< returns the pin status byte
inline constexpr std::uint8_t kUsbI2cGetAd = 0x12;     ///< returns 4 bytes (I/O2, I/O3 high/low)

/// The USB-ISS I2C mode for an I2C clock: the hardware port where it exists (100, 400,
/// 1000 kHz: 0x60 / 0x70 / 0x80), the software one at 20 and 50 kHz (0x20 / 0x30).
/// Throws RangeError for another clock ("Fixed 20,50,100,400 &1000khz").
std::uint8_t iss_i2c_mode(double i2c_hz);
/// "100 kHz hardware I2C" for 0x60 etc.; "mode 0x.." when unknown.
std::string iss_mode_name(std::uint8_t mode);
/// ISS_MODE for an I2C mode: 5A 02 <mode> <io_type> (4 bytes, "I2C Modes").
std::vector<std::uint8_t> iss_mode_command(std::uint8_t i2c_mode, std::uint8_t io_type = kIssIoTypeInputs);

/// What was found at open.
struct AdapterInfo {
  std::string dialect;           ///< the codec's name
  std::string description;       ///< "USB-ISS firmware 8, was in 100 kHz software I2C mode, now 100 kHz hardware I2C"
  int firmware{-1};              ///< USB-ISS firmware / USB-I2C revision; -1: not asked
  std::uint8_t mode_at_open{};   ///< USB-ISS: the mode ISS_VERSION reported
  std::uint8_t mode{};           ///< USB-ISS: the mode selected
  bool i2c_test{false};          ///< the scan may use I2C_TEST (USB-ISS firmware >= 5)
};

struct AdapterOpenOptions {
  double i2c_hz{100000.0};   ///< the bus clock the USB-ISS is set to
  double timeout_ms{500.0};  ///< per answer ("timing out after 500mS", usb_iss_i2c_tech.htm)
};

/// Identifies and sets up the adapter of `codec`'s dialect on `transport` (see the
/// header comment). Throws AdapterError (wrong or refusing adapter, bytes named),
/// TimeoutError when nothing answers at all, TransportError / HangupError for I/O.
AdapterInfo open_adapter(Transport& transport, const TranslatorCodec& codec, const AdapterOpenOptions& options = {});

}  // namespace dofbox
