// Control-cycle rate of the bus for 6 modules: per cycle one 2-byte setpoint write and
// one 2-byte position read per module, all in one serial write (ModuleBus::cycle),
// through SerialTransport -> a pseudo-terminal -> PtyDeviceHost -> SimulatedBench on a
// wall clock (exactly what dofbox-sim serves).
//  (a) paced as 115200 baud / 100 kHz I2C: the rate and its ratio to the wire limit
//      computed from the frame sizes with WirePacer (target >= 0.90);
//  (b) unpaced: cycles/s (target >= 2000);
//  (c) pipelined, paced: ModuleBus::submit_cycle / complete_cycle with 2 cycles in flight,
//      ratio to the overlapped wire limit (cycles back to back, WirePacer; target >= 0.95);
//  (d) single stop-and-wait transactions, paced: the same 12 transactions one
//      TranslatorClient::transact at a time, ratio to their summed wire time (target >= 0.90);
//  (e) the pseudo-terminal's own floor: SerialTransport round trips of the same frame
//      sizes against a thread that answers at once on the master (no device, no pacing).
//      Every stop-and-wait transaction crosses the PTY twice (request, reply), through the
//      kernel's tty work queue each way; that time is the simulation's, not the wire's,
//      and (d) cannot beat 1 / (wire time + PTY round trip).
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <thread>
#include <vector>

#include <poll.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "dofbox/base/clock.hpp"
#include "dofbox/bus/module_bus.hpp"
#include "dofbox/module/module_parameters.hpp"
#include "dofbox/sim/pty_device_host.hpp"
#include "dofbox/sim/pseudo_terminal.hpp"
#include "dofbox/bus/serial_transport.hpp"
#include "dofbox/sim/simulated_bench.hpp"
#include "dofbox/bus/translator_client.hpp"
#include "dofbox/bus/translator_codec.hpp"
#include "dofbox/bus/wire_time.hpp"

using namespace dofbox;

namespace {

struct Result {
  long cycles{};
  double wall_s{};
  double rate() const { return static_cast<double>(cycles) / wall_s; }
};

enum class Mode { batched, pipelined, single };

Result run(const TranslatorCodec& codec, bool pace, double seconds, int modules, Mode mode = Mode::batched,
           std::size_t in_flight = 2) {
  WallClock clock;
  SimulatedBenchOptions bench_options;
  bench_options.modules = modules;
  SimulatedBench bench(nominal_module_parameters(), clock, bench_options);
  PtyDeviceHostOptions host_options;
  host_options.pace = pace;
  PtyDeviceHost host(codec, bench, FaultPlan{}, host_options);
  SerialTransport serial(host.port());
  TranslatorClient client(serial, codec);
  ModuleBusOptions bus_options;
  bus_options.cycles_in_flight = in_flight;
  ModuleBus bus(client, RegisterMap::shipped(), bus_options);
  const RegisterMap& map = bus.map();
  const RegisterInfo* setpoint = &map.at("position_setpoint");
  const RegisterInfo* position = &map.at("encoder_position");
  std::vector<CycleWrite> writes;
  std::vector<CycleRead> reads;
  for (auto a : bench.addresses()) {
    writes.push_back({a, setpoint, 0});
    reads.push_back({a, position});
  }
  std::vector<I2cRequest> singles;  // Mode::single: the same transactions, one at a time
  auto one_cycle = [&] {
    switch (mode) {
      case Mode::batched: bus.cycle(writes, reads); break;
      case Mode::pipelined:
        if (bus.cycles_pending() == bus.pipeline_depth()) bus.complete_cycle();
        bus.submit_cycle(writes, reads);
        break;
      case Mode::single:
        singles.clear();
        for (const auto& w : writes) singles.push_back(I2cRequest::write(w.address, w.reg->address, w.reg->encode(w.raw)));
        for (const auto& q : reads) singles.push_back(I2cRequest::read(q.address, q.reg->address, 2));
        for (const auto& q : singles) client.transact(q);
        break;
    }
  };
  for (int i = 0; i < 20; ++i) one_cycle();  // warm up
  Result r;
  const auto start = std::chrono::steady_clock::now();
  double elapsed = 0.0;
  while (elapsed < seconds) {
    const auto raw = static_cast<std::int64_t>(std::lround(200.0 * std::sin(0.01 * static_cast<double>(r.cycles))));
    for (auto& w : writes) w.raw = raw;
    one_cycle();
    ++r.cycles;
    elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  // Pipelined: the cycles still in flight were submitted inside the window but complete
  // after it; count the window up to the last completion instead.
  while (bus.cycles_pending() > 0) bus.complete_cycle();
  if (mode == Mode::pipelined) {
    elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  r.wall_s = elapsed;
  for (auto a : bench.addresses()) {
    const auto& e = bus.errors(a);
    if (e.timeouts + e.protocol_errors + e.failures > 0) {
      fmt::print("  module 0x{:02X}: {} timeouts, {} protocol errors, {} failures\n", a, e.timeouts,
                 e.protocol_errors, e.failures);
    }
  }
  return r;
}

/// The wire's own limit for one cycle sent in one write from an idle line: WirePacer.
double wire_limit_hz(const TranslatorCodec& codec, int modules) {
  const RegisterInfo& sp = RegisterMap::shipped().at("position_setpoint");
  const I2cRequest w = I2cRequest::write(0x10, sp.address, sp.encode(0));
  const I2cRequest r = I2cRequest::read(0x10, RegisterMap::shipped().at("encoder_position").address, 2);
  WirePacer pacer;
  double done = 0.0;
  for (int m = 0; m < modules; ++m) {
    done = std::max(done, pacer.schedule(0.0, codec.request_size(w), codec.reply_size(w), i2c_write_bits(2)));
  }
  for (int m = 0; m < modules; ++m) {
    done = std::max(done, pacer.schedule(0.0, codec.request_size(r), codec.reply_size(r), i2c_read_bits(2)));
  }
  return 1.0 / done;
}

/// Cycles sent back to back (each as soon as the line takes it): the steady-state rate,
/// the one a client keeping two or more cycles in flight can reach.
double overlapped_limit_hz(const TranslatorCodec& codec, int modules) {
  const RegisterInfo& sp = RegisterMap::shipped().at("position_setpoint");
  const I2cRequest w = I2cRequest::write(0x10, sp.address, sp.encode(0));
  const I2cRequest r = I2cRequest::read(0x10, RegisterMap::shipped().at("encoder_position").address, 2);
  WirePacer pacer;
  constexpr int kCycles = 200;
  std::vector<double> done(kCycles, 0.0);
  for (int c = 0; c < kCycles; ++c) {
    for (int m = 0; m < modules; ++m) {
      done[c] = std::max(done[c], pacer.schedule(0.0, codec.request_size(w), codec.reply_size(w), i2c_write_bits(2)));
    }
    for (int m = 0; m < modules; ++m) {
      done[c] = std::max(done[c], pacer.schedule(0.0, codec.request_size(r), codec.reply_size(r), i2c_read_bits(2)));
    }
  }
  return (kCycles / 2) / (done[kCycles - 1] - done[kCycles / 2 - 1]);
}

/// The same transactions one at a time, each waiting for its reply: 1 / sum of wire times.
double stop_and_wait_limit_hz(const TranslatorCodec& codec, int modules) {
  const RegisterInfo& sp = RegisterMap::shipped().at("position_setpoint");
  const I2cRequest w = I2cRequest::write(0x10, sp.address, sp.encode(0));
  const I2cRequest r = I2cRequest::read(0x10, RegisterMap::shipped().at("encoder_position").address, 2);
  const double one = wire_time_s(codec.request_size(w), codec.reply_size(w), i2c_write_bits(2)) +
                     wire_time_s(codec.request_size(r), codec.reply_size(r), i2c_read_bits(2));
  return 1.0 / (modules * one);
}

/// Median round trip [s] of `out` bytes from SerialTransport to a thread on the PTY's
/// master that answers with `back` bytes as soon as a whole request has arrived.
double pty_round_trip_s(std::size_t out, std::size_t back, double seconds) {
  PseudoTerminal pty;
  std::atomic<bool> stop{false};
  std::thread answerer([&] {
    std::vector<std::uint8_t> buffer(256), reply(back, 0x5A);
    std::size_t have = 0;
    while (!stop.load()) {
      pollfd p{pty.master_fd(), POLLIN, 0};
      if (::poll(&p, 1, 50) <= 0) continue;
      const ssize_t n = ::read(pty.master_fd(), buffer.data(), buffer.size());
      if (n <= 0) continue;
      have += static_cast<std::size_t>(n);
      while (have >= out) {
        have -= out;
        [[maybe_unused]] auto w = ::write(pty.master_fd(), reply.data(), reply.size());
      }
    }
  });
  std::vector<double> trips;
  {
    SerialTransport serial(pty.slave_path());
    std::vector<std::uint8_t> request(out, 0xA5), answer(back);
    const auto start = std::chrono::steady_clock::now();
    while (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < seconds) {
      const auto t0 = std::chrono::steady_clock::now();
      serial.write(request);
      std::size_t got = 0;
      while (got < back) got += serial.read_some(std::span(answer).subspan(got), 1000.0);
      trips.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
  }
  stop = true;
  answerer.join();
  std::nth_element(trips.begin(), trips.begin() + static_cast<std::ptrdiff_t>(trips.size() / 2), trips.end());
  return trips[trips.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Control-cycle rate of 6 modules through a PTY device host (dofbox-sim's path)"};
  double seconds = 3.0;
  std::string dialect = "checked";
  int modules = 6;
  app.add_option("--seconds", seconds, "measuring time per case [s]")->check(CLI::PositiveNumber);
  app.add_option("--dialect", dialect)->check(CLI::IsMember({"checked", "devantech"}));
  app.add_option("--modules", modules)->check(CLI::Range(1, 16));
  CLI11_PARSE(app, argc, argv);
  const auto codec = make_codec(dialect);

  const RegisterInfo& sp = RegisterMap::shipped().at("position_setpoint");
  const I2cRequest w = I2cRequest::write(0x10, sp.address, sp.encode(0));
  const I2cRequest r = I2cRequest::read(0x10, 0x0C, 2);
  fmt::print("bus cycle: {} modules x (2-byte setpoint write + 2-byte position read), {} dialect\n", modules,
             codec->name());
  fmt::print("  frames: write {} out / {} back, read {} out / {} back\n", codec->request_size(w),
             codec->reply_size(w), codec->request_size(r), codec->reply_size(r));
  const double limit = wire_limit_hz(*codec, modules);
  const Result paced = run(*codec, true, seconds, modules);
  fmt::print("(a) paced 115200 baud / 100 kHz I2C: {:.1f} cycles/s ({} in {:.2f} s); wire limit {:.1f} Hz; "
             "ratio {:.3f} (target >= 0.90)\n", paced.rate(), paced.cycles, paced.wall_s, limit, paced.rate() / limit);
  const Result unpaced = run(*codec, false, seconds, modules);
  fmt::print("(b) unpaced: {:.0f} cycles/s ({} in {:.2f} s), {:.1f} us per cycle (target >= 2000)\n",
             unpaced.rate(), unpaced.cycles, unpaced.wall_s, 1e6 / unpaced.rate());
  const double overlapped = overlapped_limit_hz(*codec, modules);
  const Result pipelined = run(*codec, true, seconds, modules, Mode::pipelined, 2);
  fmt::print("(c) pipelined, 2 cycles in flight, paced: {:.1f} cycles/s ({} in {:.2f} s); overlapped wire limit "
             "{:.1f} Hz\n", pipelined.rate(), pipelined.cycles, pipelined.wall_s, overlapped);
  fmt::print("pipelined cycle rate / overlapped wire limit: {:.3f} (target >= 0.95)\n", pipelined.rate() / overlapped);
  const double single_limit = stop_and_wait_limit_hz(*codec, modules);
  const Result single = run(*codec, true, seconds, modules, Mode::single);
  fmt::print("(d) single stop-and-wait transactions, paced: {:.1f} x {} per s ({:.0f} transactions/s); wire limit "
             "{:.1f} x {} per s\n", single.rate(), 2 * modules, single.rate() * 2 * modules, single_limit, 2 * modules);
  fmt::print("stop-and-wait transactions / wire limit: {:.3f} (target >= 0.90)\n", single.rate() / single_limit);
  const double trip_w = pty_round_trip_s(codec->request_size(w), codec->reply_size(w), 1.0);
  const double trip_r = pty_round_trip_s(codec->request_size(r), codec->reply_size(r), 1.0);
  const double per_cycle_s = 1.0 / single.rate();
  const double wire_cycle_s = 1.0 / single_limit;
  const double floor_cycle_s = wire_cycle_s + modules * (trip_w + trip_r);
  fmt::print("(e) bare PTY round trip (median, no device): {:.0f} us (write frame), {:.0f} us (read frame); "
             "stop-and-wait limit with it {:.1f} x {} per s\n", 1e6 * trip_w, 1e6 * trip_r, 1.0 / floor_cycle_s,
             2 * modules);
  fmt::print("stop-and-wait transactions / (wire + bare PTY) limit: {:.3f}; time per transaction beyond the wire "
             "{:.0f} us, of which the bare PTY {:.0f} us\n", floor_cycle_s / per_cycle_s,
             1e6 * (per_cycle_s - wire_cycle_s) / (2 * modules), 1e6 * (trip_w + trip_r) / 2);
  return 0;
}
