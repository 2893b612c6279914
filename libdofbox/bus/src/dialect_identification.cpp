#include "dofbox/bus/dialect_identification.hpp"

#include <algorithm>
#include <chrono>
#include <memory>
#include <thread>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "dofbox/bus/bus_errors.hpp"
#include "dofbox/bus/devantech_adapter.hpp"
#include "dofbox/bus/dialect_description.hpp"
#include "dofbox/bus/module_bus.hpp"
#include "dofbox/bus/serial_transport.hpp"
#include "dofbox/bus/translator_client.hpp"
#include "dofbox/bus/translator_codec.hpp"
#include "dofbox/module/register_map.hpp"

namespace dofbox {

namespace {

/// Passes every byte through and keeps a copy: each write opens an exchange, the reads
/// until the next write belong to it.
class RecordingTransport final : public Transport {
 public:
  RecordingTransport(Transport& inner, std::vector<WireExchange>& log) : inner_(inner), log_(log) {}
  std::string label;

  void write(std::span<const std::uint8_t> bytes) override {
    log_.push_back(WireExchange{label, std::vector<std::uint8_t>(bytes.begin(), bytes.end()), {}});
    inner_.write(bytes);
  }
  std::size_t read_some(std::span<std::uint8_t> buffer, double timeout_ms) override {
    const std::size_t n = inner_.read_some(buffer, timeout_ms);
    if (n > 0) {
      if (log_.empty()) log_.push_back(WireExchange{"before anything was sent", {}, {}});
      log_.back().received.insert(log_.back().received.end(), buffer.begin(),
                                  buffer.begin() + static_cast<std::ptrdiff_t>(n));
    }
    return n;
  }
  void discard_input() override { inner_.discard_input(); }
  const std::string& name() const override { return inner_.name(); }

  /// Whether anything came back since exchange `from`.
  bool received_since(std::size_t from) const {
    for (std::size_t i = from; i < log_.size(); ++i) {
      if (!log_[i].received.empty()) return true;
    }
    return false;
  }
  std::size_t exchanges() const { return log_.size(); }

 private:
  Transport& inner_;
  std::vector<WireExchange>& log_;
};

/// Whether the dialect's answers carry enough to tell a real reply from noise: a
/// checksum or status byte, or a handshake that expects a fixed byte.
bool self_identifying(const TranslatorCodec& codec) {
  if (codec.detects_corruption()) return true;
  if (codec.name() == "usb-iss") return true;  // ISS_VERSION's module id 7
  if (const DialectDescription* d = codec.description()) {
    for (const HandshakeStep& s : d->handshake) {
      for (const auto& b : s.expect) {
        if (b) return true;
      }
    }
  }
  return false;
}

void run_trial(const std::string& port, DialectTrial& trial, const IdentifyOptions& o) {
  std::unique_ptr<TranslatorCodec> codec;
  try {
    codec = make_codec(trial.dialect);
  } catch (const Error& e) {
    trial.finding = fmt::format("not tried: {}", e.what());
    return;
  }
  SerialOptions serial_options;
  serial_options.baud_rate = codec->serial_format().baud;
  serial_options.stop_bits = codec->serial_format().stop_bits;
  serial_options.force = o.force_port;
  SerialTransport serial(port, serial_options);
  RecordingTransport line(serial, trial.exchanges);
  const auto garbled_or_silent = [&](std::size_t from) {
    return line.received_since(from) ? DialectTrial::Outcome::garbled : DialectTrial::Outcome::silent;
  };

  line.label = "open-time handshake";
  AdapterOpenOptions open_options;
  open_options.timeout_ms = o.timeout_ms;
  AdapterInfo adapter;
  try {
    adapter = open_adapter(line, *codec, open_options);
  } catch (const TimeoutError& e) {
    trial.outcome = garbled_or_silent(0);
    trial.finding = e.detail();
    return;
  } catch (const AdapterError& e) {
    trial.outcome = DialectTrial::Outcome::garbled;
    trial.finding = e.detail();
    return;
  }

  TranslatorClientOptions client_options;
  client_options.timeout_ms = o.timeout_ms;
  client_options.retries = 0;
  TranslatorClient client(line, *codec, client_options);
  client.set_adapter(adapter);
  const RegisterInfo& id = RegisterMap::shipped().at("device_id");
  const std::size_t read_at = line.exchanges();
  line.label = fmt::format("read device_id of 0x{:02X}", kFirstModuleAddress);
  I2cReply reply;
  try {
    reply = client.transact(I2cRequest::read(kFirstModuleAddress, id.address, 1));
  } catch (const TimeoutError& e) {
    trial.outcome = garbled_or_silent(read_at);
    trial.finding = trial.outcome == DialectTrial::Outcome::silent
                        ? fmt::format("no answer to a read of device_id (0x{:02X}) within {} ms", kFirstModuleAddress,
                                      o.timeout_ms)
                        : fmt::format("a read of device_id got a reply of the wrong length: {}", e.detail());
    return;
  } catch (const ProtocolError& e) {
    trial.outcome = DialectTrial::Outcome::garbled;
    trial.finding = fmt::format("a read of device_id was answered, but not in this dialect: {}", e.detail());
    return;
  }
  std::string first = reply.status == I2cStatus::ack
                          ? fmt::format("device_id of 0x{:02X} reads 0x{:02X}{}", kFirstModuleAddress,
                                        reply.data.empty() ? 0 : reply.data[0],
                                        !reply.data.empty() && reply.data[0] == kDofBoxDeviceId ? " (a DOF BOX module)"
                                                                                                : "")
                          : fmt::format("module 0x{:02X}: {}", kFirstModuleAddress, to_string(reply.status));
  line.label = "scan (device_id reads)";
  ModuleBus bus(client);
  try {
    trial.modules = bus.scan();
  } catch (const BusError& e) {
    trial.outcome = DialectTrial::Outcome::garbled;
    trial.finding = fmt::format("{}; then the scan failed: {}", first, e.detail());
    return;
  }
  if (!trial.modules.empty() || self_identifying(*codec)) {
    trial.outcome = DialectTrial::Outcome::answered;
    trial.finding = fmt::format("{}; {}; {} DOF BOX module{} found{}", adapter.description, first, trial.modules.size(),
                                trial.modules.size() == 1 ? "" : "s",
                                trial.modules.empty() ? " (power? I2C cable?)" : "");
    return;
  }
  trial.outcome = DialectTrial::Outcome::garbled;
  trial.finding = fmt::format("{}; no DOF BOX module found, and this dialect's replies carry no check, so they "
                              "may be noise",
                              first);
}

}  // namespace

std::string to_string(DialectTrial::Outcome outcome) {
  switch (outcome) {
    case DialectTrial::Outcome::answered: return "answered";
    case DialectTrial::Outcome::garbled: return "not this dialect";
    case DialectTrial::Outcome::silent: return "no answer";
  }
  return "?";
}

std::vector<std::string> identification_candidates() {
  std::vector<std::string> out{"checked", "usb-iss", "usb-i2c"};
  for (const auto& file : shipped_dialect_files()) {
    try {
      const DialectDescription d = load_dialect_description(file);
      if (std::find(out.begin(), out.end(), d.name) == out.end()) out.push_back(file.string());
    } catch (const Error&) {
      out.push_back(file.string());  // its trial reports why it does not read
    }
  }
  return out;
}

std::vector<DialectTrial> identify_dialects(const std::string& port, const std::vector<std::string>& dialects,
                                            const IdentifyOptions& options) {
  std::vector<DialectTrial> trials;
  for (const std::string& dialect : dialects) {
    if (!trials.empty()) {
      // Longer than a device's frame gap: what the last trial left half-sent is dropped.
      std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(options.quiet_between_ms));
    }
    DialectTrial trial;
    trial.dialect = dialect;
    run_trial(port, trial, options);
    trials.push_back(std::move(trial));
  }
  return trials;
}

}  // namespace dofbox
