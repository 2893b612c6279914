#pragma once
// Which dialect does the box on this port speak? `dofbox --port P identify` tries each
// known dialect in turn: the port opened at the dialect's line settings, its open-time
// handshake (adapter commands only), then one harmless read - device_id of the kit's
// first module - and, when that was understood, a scan (reads only). Nothing is ever
// written to a module. Every byte sent and received is kept, so that the report can
// show a teaching assistant what the box said to each attempt.
#include <cstdint>
#include <string>
#include <vector>

namespace dofbox {

/// One exchange of a trial: what went out and what came back before the next write.
struct WireExchange {
  std::string what;                    ///< "ISS_VERSION", "read device_id of 0x10", ...
  std::vector<std::uint8_t> sent;
  std::vector<std::uint8_t> received;
};

struct DialectTrial {
  enum class Outcome {
    answered,  ///< the box answered in this dialect (modules may still be absent)
    garbled,   ///< bytes came back, but not as this dialect frames them
    silent,    ///< nothing came back
  };
  std::string dialect;                 ///< as given to make_codec ("checked", a file)
  Outcome outcome{Outcome::silent};
  std::string finding;                 ///< one line: what happened
  std::vector<std::uint8_t> modules;   ///< answered: the DOF BOX modules the scan found
  std::vector<WireExchange> exchanges;
};

struct IdentifyOptions {
  double timeout_ms{200.0};   ///< per answer
  bool force_port{false};     ///< open a port another program holds
  double quiet_between_ms{60.0};  ///< between trials: longer than a device's frame gap
};

/// The dialects `identify` tries: checked, usb-iss, usb-i2c, then every shipped dialect
/// file (data/dialects/*.toml) whose name is none of those.
std::vector<std::string> identification_candidates();

/// Tries each of `dialects` on `port`. Throws TransportError when the port cannot be
/// opened at all (missing, busy, no permission); every other failure is a trial's
/// finding.
std::vector<DialectTrial> identify_dialects(const std::string& port, const std::vector<std::string>& dialects,
                                            const IdentifyOptions& options = {});

std::string to_string(DialectTrial::Outcome outcome);

}  // namespace dofbox
