#include "dofbox/sim/pty_device_host.hpp"

#include "dofbox/base/clock.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <deque>
#include <vector>

#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <fmt/format.h>

#include "dofbox/bus/bus_errors.hpp"
#include "dofbox/bus/wire_time.hpp"

namespace dofbox {

namespace {
using WallTime = std::chrono::steady_clock;

struct PendingReply {
  WallTime::time_point due;
  std::vector<std::uint8_t> bytes;
};
}  // namespace

PtyDeviceHost::PtyDeviceHost(const TranslatorCodec& codec, I2cTarget& target, FaultPlan faults,
                             PtyDeviceHostOptions options)
    : port_(pty_.slave_path()), options_(options), device_(codec, target, faults, options.device) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) {
    throw TransportError(BusLocation{port_, {}, {}},
                         fmt::format("pipe failed: {}", std::strerror(errno)));
  }
  wake_read_fd_ = fds[0];
  wake_write_fd_ = fds[1];
  ::fcntl(wake_read_fd_, F_SETFL, O_NONBLOCK);
  ::fcntl(pty_.master_fd(), F_SETFL, ::fcntl(pty_.master_fd(), F_GETFL) | O_NONBLOCK);
  thread_ = std::thread([this] { serve(); });
}

PtyDeviceHost::~PtyDeviceHost() {
  stop_ = true;
  wake();
  if (thread_.joinable()) thread_.join();
  ::close(wake_read_fd_);
  ::close(wake_write_fd_);
}

void PtyDeviceHost::wake() {
  const char c = 1;
  [[maybe_unused]] auto n = ::write(wake_write_fd_, &c, 1);
}

void PtyDeviceHost::hang_up() {
  hang_up_now_ = true;
  wake();
  // Wait until the thread has closed the master, so the caller observes the hang-up.
  while (!hung_up_.load() && thread_.joinable() && !stop_.load()) {
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
}

DeviceStats PtyDeviceHost::stats() const {
  std::lock_guard lock(device_mutex_);
  return device_.stats();
}

void PtyDeviceHost::serve() {
  // A paced reply is due at a precise instant; Linux lets a normal thread's timers fire
  // up to 50 us late by default (timer slack), which is ~4 % of a single transaction's
  // 1.25 ms. One nanosecond of slack for this thread only.
  ::prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
  const int master = pty_.master_fd();
  WirePacer pacer(options_.baud, options_.i2c_hz);
  const WallTime::time_point epoch = WallTime::now();
  auto seconds_since_epoch = [&](WallTime::time_point t) {
    return std::chrono::duration<double>(t - epoch).count();
  };
  std::deque<PendingReply> pending;
  std::vector<std::uint8_t> out;  // bytes due and not yet written (master full)
  bool client_present = false;
  std::uint8_t buffer[4096];
  // Timer lateness learnt (see the wait below); the margin left for polling; the most
  // that is ever learnt (under heavy load the mean would otherwise become a long spin).
  long long lateness_ns = 0;
  constexpr long long kSpinMarginNs = 20'000;
  constexpr long long kMaxLatenessNs = 200'000;

  // FIONREAD on a slave fd of our own counts the bytes the client has not yet read.
  auto wait_while_slave_unread = [&](std::chrono::milliseconds limit) {
    const int slave = ::open(pty_.slave_path().c_str(), O_RDONLY | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
    if (slave < 0) return;
    const auto give_up = WallTime::now() + limit;
    int unread = 0;
    while (::ioctl(slave, FIONREAD, &unread) == 0 && unread > 0 && WallTime::now() < give_up) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    ::close(slave);
  };
  auto close_line = [&] {
    pty_.close_master();
    hung_up_ = true;
  };

  while (!stop_.load()) {
    if (hang_up_now_.load()) {
      close_line();
      break;
    }
    // Move due replies to the output buffer.
    const auto now = WallTime::now();
    while (!pending.empty() && pending.front().due <= now) {
      out.insert(out.end(), pending.front().bytes.begin(), pending.front().bytes.end());
      pending.pop_front();
    }
    if (!out.empty()) {
      const ssize_t n = ::write(master, out.data(), out.size());
      if (n > 0) {
        out.erase(out.begin(), out.begin() + n);
      } else if (n < 0 && errno != EAGAIN && errno != EINTR) {
        out.clear();  // client gone (EIO): its replies are lost, as on a real line
      }
    }
    bool hang_up_fault = false;
    {
      std::lock_guard lock(device_mutex_);
      hang_up_fault = device_.hang_up_requested();
    }
    if (hang_up_fault && pending.empty() && out.empty()) {
      // Give the client a moment to read the last reply before the line drops (the fault
      // is "answered, then hung up": closing the master discards what the slave has not
      // read). 2 ms lets the tty layer move the reply into the slave's queue; then wait
      // while the client has not read it (descheduled on a loaded machine: the 2 ms alone
      // lost the reply about once in a full -j2 suite at load 5), at most 1 s.
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      wait_while_slave_unread(std::chrono::seconds(1));
      close_line();
      break;
    }

    // Nanosecond timeout (ppoll): a paced reply is sent when it is due, not up to a
    // millisecond later, which would cost a paced 6-module cycle ~10 % of its rate.
    //
    // Even so, timers on this kind of machine (a virtual machine) fire late: 118 us on
    // average for a 1.2 ms sleep at a load of 4, a tenth of a single transaction. So the
    // thread learns its own lateness (a running mean of how late its timed wake-ups
    // came) and asks to be woken that much early, then polls without a timeout for the
    // remaining few microseconds: replies leave on time, at the cost of a short spin
    // per paced reply (none when unpaced: those replies are due at once).
    long long timeout_ns = 50'000'000;
    bool timed = false;
    if (!pending.empty()) {
      const long long wait = std::chrono::duration_cast<std::chrono::nanoseconds>(
          pending.front().due - WallTime::now()).count();
      const long long early = lateness_ns + kSpinMarginNs;
      timed = wait > early;
      timeout_ns = std::clamp<long long>(timed ? wait - early : 0, 0, timeout_ns);
    }
    if (!out.empty()) timeout_ns = std::min<long long>(timeout_ns, 1'000'000);
    const timespec timeout{static_cast<time_t>(timeout_ns / 1'000'000'000),
                           static_cast<long>(timeout_ns % 1'000'000'000)};
    pollfd fds[2] = {{master, POLLIN, 0}, {wake_read_fd_, POLLIN, 0}};
    const auto asked = WallTime::now() + std::chrono::nanoseconds(timeout_ns);
    const int rc = ::ppoll(fds, 2, &timeout, nullptr);
    if (rc < 0 && errno != EINTR) break;
    if (rc == 0 && timed) {
      const long long late = std::chrono::duration_cast<std::chrono::nanoseconds>(WallTime::now() - asked).count();
      lateness_ns += (std::clamp<long long>(late, 0, kMaxLatenessNs) - lateness_ns) / 8;
    }
    if (fds[1].revents & POLLIN) {
      char drain[64];
      while (::read(wake_read_fd_, drain, sizeof drain) > 0) {
      }
      continue;
    }
    if (fds[0].revents & (POLLIN | POLLHUP | POLLERR)) {
      const ssize_t n = ::read(master, buffer, sizeof buffer);
      // The request was on the line from the moment it was read, not from when the
      // device model had finished with it: the model's own time is not wire time.
      const auto arrival = WallTime::now();
      if (n > 0) {
        if (!client_present) client_present = true;
        std::vector<DeviceTransaction> done;
        {
          std::lock_guard lock(device_mutex_);
          done = device_.feed(std::span<const std::uint8_t>(buffer, static_cast<std::size_t>(n)));
        }
        if (options_.simulated_clock != nullptr) {
          // Simulated time: the frames ran at the clock's present; the clock moves on
          // to the moment the last reply would have reached the PC.
          SimulatedClock& clock = *options_.simulated_clock;
          const double sent_s = clock.now_s();
          double last_s = sent_s;
          for (const auto& t : done) {
            last_s = std::max(last_s, pacer.schedule(sent_s, t.request_bytes,
                                                     t.reply_bytes.size(), t.i2c_bits));
          }
          clock.sleep_until(last_s);
        }
        for (auto& t : done) {
          if (t.reply_bytes.empty()) continue;
          WallTime::time_point due = arrival;
          if (options_.pace && options_.simulated_clock == nullptr) {
            // A PTY delivers the request at once; charge its serial time from the
            // moment it arrived (frames of one batch queue up on the request line).
            const double sent_s = seconds_since_epoch(arrival);
            const double ready_s = pacer.schedule(sent_s, t.request_bytes,
                                                  t.reply_bytes.size(), t.i2c_bits);
            due = epoch + std::chrono::duration_cast<WallTime::duration>(
                              std::chrono::duration<double>(ready_s));
          }
          pending.push_back(PendingReply{due, std::move(t.reply_bytes)});
        }
      } else if (n == 0 || errno == EIO || (fds[0].revents & POLLHUP)) {
        // No client has the slave open (never opened yet, or it closed the port): the
        // master reports POLLHUP continuously, so wait on the wake pipe only and look
        // again a few milliseconds later.
        if (client_present) {
          client_present = false;
          ++client_hangups_;
          std::lock_guard lock(device_mutex_);
          device_.reset();
          pending.clear();
          out.clear();
          pacer.reset();
        }
        pollfd wake_only{wake_read_fd_, POLLIN, 0};
        ::poll(&wake_only, 1, 2);
      }
    }
  }
}

}  // namespace dofbox
