#include "dofbox/module_bus.hpp"

#include <fmt/format.h>

#include "dofbox/bus_errors.hpp"
#include "dofbox/errors.hpp"
#include "dofbox/wire_time.hpp"

namespace dofbox {

ModuleBus::ModuleBus(TranslatorClient& client, const RegisterMap& map) : client_(client), map_(map) {}

std::int64_t ModuleBus::get_raw(std::uint8_t address, std::string_view name) {
  const RegisterInfo& r = map_.at(name);
  if (!r.readable()) throw Error(fmt::format("register {} is write-only", name));
  ++errors_[address].transactions;
  try {
    const auto bytes = client_.read_register(address, r.address, static_cast<std::size_t>(r.size_bytes()));
    return r.decode(bytes);
  } catch (const BusError&) {
    ++errors_[address].failures;
    throw;
  }
}

double ModuleBus::get(std::uint8_t address, std::string_view name) {
  const RegisterInfo& r = map_.at(name);
  return r.to_si(get_raw(address, name));
}

void ModuleBus::set_raw(std::uint8_t address, std::string_view name, std::int64_t raw) {
  const RegisterInfo& r = map_.at(name);
  if (!r.writable()) throw Error(fmt::format("register {} is read-only", name));
  r.check_raw(raw);
  ++errors_[address].transactions;
  try {
    client_.write_register(address, r.address, r.encode(raw));
  } catch (const BusError&) {
    ++errors_[address].failures;
    throw;
  }
}

void ModuleBus::set(std::uint8_t address, std::string_view name, double value) {
  const RegisterInfo& r = map_.at(name);
  set_raw(address, name, r.from_si(value));
}

std::vector<std::pair<const RegisterInfo*, std::int64_t>> ModuleBus::dump(std::uint8_t address) {
  std::vector<std::pair<const RegisterInfo*, std::int64_t>> out;
  for (const RegisterInfo& r : map_.registers()) {
    if (r.readable()) out.emplace_back(&r, get_raw(address, r.name));
  }
  return out;
}

std::vector<std::uint8_t> ModuleBus::scan(std::uint8_t first, std::uint8_t last) {
  const RegisterInfo& id = map_.at("device_id");
  std::vector<std::uint8_t> found;
  for (int a = first; a <= last; ++a) {
    const auto address = static_cast<std::uint8_t>(a);
    // An absent module is a status, not an exception; a timeout (a broken line) propagates.
    const I2cReply reply = client_.transact(I2cRequest::read(address, id.address, 1));
    if (reply.status == I2cStatus::ack && id.decode(reply.data) == kDofBoxDeviceId) {
      found.push_back(address);
    }
  }
  return found;
}

std::vector<I2cReply> ModuleBus::batch(const std::vector<I2cRequest>& requests) {
  const TranslatorCodec& codec = client_.codec();
  Transport& transport = client_.transport();
  std::vector<std::uint8_t> out;
  std::vector<std::size_t> reply_sizes;
  std::size_t request_bytes = 0;
  std::size_t reply_bytes = 0;
  for (const I2cRequest& q : requests) {
    const auto frame = codec.encode_request(q);
    out.insert(out.end(), frame.begin(), frame.end());
    request_bytes += frame.size();
    reply_sizes.push_back(codec.reply_size(q));
    reply_bytes += reply_sizes.back();
  }
  transport.write(out);
  // Whole-cycle timeout: the client's per-transaction budget plus the cycle's wire time.
  const double timeout_ms = client_.options().timeout_ms + 1e3 * serial_time_s(request_bytes + reply_bytes) +
                            1e3 * i2c_time_s(static_cast<int>(requests.size()) * i2c_read_bits(4));
  std::vector<std::uint8_t> in(reply_bytes);
  const std::size_t got = transport.read(in, timeout_ms);

  std::vector<I2cReply> replies(requests.size());
  std::vector<bool> done(requests.size(), false);
  std::size_t offset = 0;
  bool line_in_step = true;
  for (std::size_t i = 0; i < requests.size(); ++i) {
    auto& counters = errors_[requests[i].address];
    ++counters.transactions;
    if (!line_in_step || offset + reply_sizes[i] > got) {
      ++counters.timeouts;
      line_in_step = false;
      continue;
    }
    try {
      replies[i] = codec.decode_reply(requests[i], std::span(in).subspan(offset, reply_sizes[i]));
      done[i] = true;
    } catch (const ProtocolError&) {
      // A bad reply may also mean the line slipped (a dropped byte): stop trusting the
      // offsets from here on and retry the rest one by one.
      ++counters.protocol_errors;
      line_in_step = false;
    }
    offset += reply_sizes[i];
  }
  bool all_done = true;
  for (bool d : done) all_done = all_done && d;
  if (!all_done) {
    // Resynchronise: let late bytes arrive, then drop them, before single retries.
    std::uint8_t sink[256];
    while (transport.read_some(sink, client_.options().drain_quiet_ms + 1.0) > 0) {
    }
    transport.discard_input();
    for (std::size_t i = 0; i < requests.size(); ++i) {
      if (done[i]) continue;
      try {
        replies[i] = client_.transact(requests[i]);
      } catch (const BusError&) {
        ++errors_[requests[i].address].failures;
        throw;
      }
    }
  }
  return replies;
}

std::vector<std::int64_t> ModuleBus::cycle(std::span<const CycleWrite> writes,
                                           std::span<const CycleRead> reads) {
  std::vector<I2cRequest> requests;
  requests.reserve(writes.size() + reads.size());
  for (const CycleWrite& w : writes) {
    if (w.reg == nullptr || !w.reg->writable()) throw Error("cycle: write to a missing or read-only register");
    w.reg->check_raw(w.raw);
    requests.push_back(I2cRequest::write(w.address, w.reg->address, w.reg->encode(w.raw)));
  }
  for (const CycleRead& r : reads) {
    if (r.reg == nullptr || !r.reg->readable()) throw Error("cycle: read of a missing or write-only register");
    requests.push_back(I2cRequest::read(r.address, r.reg->address, static_cast<std::size_t>(r.reg->size_bytes())));
  }
  const std::vector<I2cReply> replies = batch(requests);
  std::vector<std::int64_t> values;
  values.reserve(reads.size());
  for (std::size_t i = 0; i < requests.size(); ++i) {
    const I2cReply& reply = replies[i];
    const I2cRequest& q = requests[i];
    if (reply.status != I2cStatus::ack) {
      ++errors_[q.address].nacks;
      ++errors_[q.address].failures;
      throw NackError(BusLocation{client_.transport().name(), q.address, q.reg},
                      fmt::format("{} in a control cycle", to_string(reply.status)),
                      reply.status == I2cStatus::absent);
    }
    if (i >= writes.size()) values.push_back(reads[i - writes.size()].reg->decode(reply.data));
  }
  return values;
}

std::size_t ModuleBus::stop_all(std::span<const std::uint8_t> addresses) noexcept {
  std::size_t unconfirmed = 0;
  const RegisterInfo* mode = map_.find("mode");
  for (std::uint8_t a : addresses) {
    try {
      client_.write_register(a, mode->address, mode->encode(0));
    } catch (...) {
      ++unconfirmed;
    }
  }
  return unconfirmed;
}

}  // namespace dofbox
