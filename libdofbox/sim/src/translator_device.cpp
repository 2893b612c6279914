#include "dofbox/sim/translator_device.hpp"

#include <utility>

#include "dofbox/bus/dialect_description.hpp"
#include "dofbox/bus/wire_time.hpp"

namespace dofbox {

TranslatorDevice::TranslatorDevice(const TranslatorCodec& codec, I2cTarget& target,
                                   FaultPlan faults, TranslatorDeviceOptions options)
    : codec_(codec), target_(target), faults_(faults), options_(options), rng_(faults.seed) {
  if (const auto model = DevantechEmulation::model_of(codec.name())) {
    adapter_.emplace(*model, target, options.adapter);
  }
}

DeviceTransaction TranslatorDevice::run_adapter_command(std::vector<std::uint8_t> command) {
  DeviceTransaction t;
  t.request_bytes = command.size();
  ++stats_.adapter_commands;
  if (adapter_) {
    DevantechEmulation::Result r = adapter_->execute(command);
    t.i2c_bits = r.i2c_bits;
    t.reply_bytes = std::move(r.reply);
  } else if (const DialectDescription* d = codec_.description()) {
    // A dialect file's own adapter: its handshake steps answered as the file says.
    for (const HandshakeStep& s : d->handshake) {
      if (s.send == command) t.reply_bytes = s.answer;
    }
  }
  t.adapter_command = std::move(command);
  return t;
}

void TranslatorDevice::corrupt(std::vector<std::uint8_t>& bytes, double rate) {
  if (rate <= 0.0) return;
  std::bernoulli_distribution hit(rate);
  std::uniform_int_distribution<int> bit(0, 7);
  for (auto& b : bytes) {
    if (hit(rng_)) {
      b = static_cast<std::uint8_t>(b ^ (1u << bit(rng_)));
      ++stats_.bytes_corrupted;
    }
  }
}

void TranslatorDevice::reset() {
  if (!buffer_.empty()) ++stats_.partial_frames_discarded;
  buffer_.clear();
}

std::vector<DeviceTransaction> TranslatorDevice::feed(std::span<const std::uint8_t> bytes) {
  std::vector<DeviceTransaction> out;
  if (bytes.empty()) return out;
  const auto now = std::chrono::steady_clock::now();
  if (options_.frame_gap_ms > 0.0 && !buffer_.empty() &&
      std::chrono::duration<double, std::milli>(now - last_byte_).count() >
          options_.frame_gap_ms) {
    reset();
  }
  last_byte_ = now;
  std::vector<std::uint8_t> received(bytes.begin(), bytes.end());
  corrupt(received, faults_.corrupt_request_rate);
  buffer_.insert(buffer_.end(), received.begin(), received.end());

  std::size_t start = 0;
  while (start < buffer_.size()) {
    const RequestParse parse =
        codec_.parse_request(std::span<const std::uint8_t>(buffer_).subspan(start));
    if (parse.kind == RequestParse::Kind::incomplete) break;
    if (parse.kind == RequestParse::Kind::garbage) {
      if (parse.crc_failed) {
        ++stats_.crc_failures;
      } else {
        stats_.garbage_bytes += parse.consumed;
      }
      start += parse.consumed;
      continue;
    }
    start += parse.consumed;
    if (parse.kind == RequestParse::Kind::adapter_command) {
      out.push_back(run_adapter_command(parse.command));
      continue;
    }
    ++stats_.frames;
    out.push_back(run(parse.request, parse.consumed));
    if (hang_up_requested_) break;
  }
  buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(start));
  if (hang_up_requested_) buffer_.clear();
  return out;
}

DeviceTransaction TranslatorDevice::run(const I2cRequest& request, std::size_t request_bytes) {
  DeviceTransaction t;
  t.request = request;
  t.request_bytes = request_bytes;
  const bool is_write = request.direction == I2cDirection::write;
  t.i2c_bits = is_write ? i2c_write_bits(request.length) : i2c_read_bits(request.length);
  const std::size_t frame = stats_.frames;

  if (faults_.silent_after_frames != 0 && frame > faults_.silent_after_frames) {
    t.reply_suppressed = true;
    ++stats_.replies_suppressed;
    return t;
  }

  if (faults_.nack_address && *faults_.nack_address == request.address) {
    t.reply.status = I2cStatus::absent;
  } else if (adapter_ && !adapter_->i2c_enabled()) {
    t.reply.status = I2cStatus::absent;  // USB-ISS in a non-I2C mode: nothing reaches the bus
  } else if (is_write) {
    t.reply.status = target_.write(request.address, request.reg, request.data);
  } else {
    t.reply.data.assign(request.length, 0);
    t.reply.status = target_.read(request.address, request.reg, t.reply.data);
    if (t.reply.status != I2cStatus::ack) t.reply.data.clear();
  }
  if (adapter_ && t.reply.status == I2cStatus::ack) {
    adapter_->note_register_access(request.address, static_cast<std::uint8_t>(request.reg + request.length));
  }
  if (faults_.reset_module_after_frames != 0 && frame == faults_.reset_module_after_frames) {
    target_.reset_module(request.address);
  }

  ++replies_;
  if (faults_.drop_every_nth_reply != 0 && replies_ % faults_.drop_every_nth_reply == 0) {
    t.reply_suppressed = true;
    ++stats_.replies_suppressed;
  } else {
    t.reply_bytes = codec_.encode_reply(request, t.reply);
    corrupt(t.reply_bytes, faults_.corrupt_reply_rate);
  }
  if (faults_.hang_up_after_frames != 0 && frame >= faults_.hang_up_after_frames) {
    hang_up_requested_ = true;
  }
  return t;
}

std::vector<std::uint8_t> TranslatorDevice::feed_bytes(std::span<const std::uint8_t> bytes) {
  std::vector<std::uint8_t> out;
  for (const auto& t : feed(bytes)) {
    out.insert(out.end(), t.reply_bytes.begin(), t.reply_bytes.end());
  }
  return out;
}

InProcessTranslator::InProcessTranslator(std::string name, const TranslatorCodec& codec,
                                         I2cTarget& target, FaultPlan faults,
                                         TranslatorDeviceOptions options)
    : device_(codec, target, faults, options),
      transport_(std::move(name), [this](std::span<const std::uint8_t> bytes) {
        std::vector<std::uint8_t> reply = device_.feed_bytes(bytes);
        if (device_.hang_up_requested()) {
          transport_.deliver(reply);
          transport_.hang_up();
          return std::vector<std::uint8_t>{};
        }
        return reply;
      }) {}

}  // namespace dofbox
