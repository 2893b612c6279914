#include "dofbox/bus/serial_transport.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <vector>

#include <boost/asio/io_context.hpp>
#include <boost/asio/read.hpp>
#include <boost/asio/serial_port.hpp>
#include <boost/asio/write.hpp>
#include <fmt/format.h>
#include <fmt/ranges.h>

#ifndef _WIN32
#include <fcntl.h>
#include <poll.h>
#include <unistd.h>
#include <sys/file.h>
#include <sys/ioctl.h>
#include <termios.h>
#endif

#include "dofbox/bus/bus_errors.hpp"
#include "dofbox/bus/port_holders.hpp"

namespace dofbox {

namespace asio = boost::asio;

namespace {

bool is_com_name(std::string_view port) {
  if (port.size() < 4) return false;
  auto upper = [](char c) { return static_cast<char>(std::toupper(static_cast<unsigned char>(c))); };
  if (upper(port[0]) != 'C' || upper(port[1]) != 'O' || upper(port[2]) != 'M') return false;
  return std::all_of(port.begin() + 3, port.end(),
                     [](char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; });
}

std::string present_ports() {
#ifdef _WIN32
  return "see Device Manager > Ports (COM & LPT)";
#else
  std::vector<std::string> found;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator("/dev", ec)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("ttyUSB", 0) == 0 || name.rfind("ttyACM", 0) == 0) {
      found.push_back(entry.path().string());
    }
  }
  std::sort(found.begin(), found.end());
  if (found.empty()) return "no USB serial port is present (/dev/ttyUSB*, /dev/ttyACM*)";
  return fmt::format("present: {}", fmt::join(found, ", "));
#endif
}

BusLocation at(const std::string& port) { return BusLocation{port, {}, {}}; }

#ifdef _WIN32
bool is_hangup(const boost::system::error_code& ec) {
  return ec == asio::error::eof || ec == boost::system::errc::io_error ||
         ec == boost::system::errc::broken_pipe || ec == boost::system::errc::no_such_device;
}
#endif

}  // namespace

std::string serial_device_path(std::string_view port, bool windows) {
  if (windows) {
    if (is_com_name(port)) return std::string("\\\\.\\") + std::string(port);
    return std::string(port);
  }
  if (is_com_name(port)) {
    throw TransportError(
        at(std::string(port)),
        "COMn is a Windows port name; on Linux the translator is /dev/ttyUSB0 or "
        "/dev/ttyACM0 (USB adapter) or /dev/ttyS0 (built-in port)");
  }
  return std::string(port);
}

std::string serial_open_advice(std::string_view port, int errno_value) {
  switch (errno_value) {
    case ENOENT:
    case ENODEV:
    case ENXIO:
      return fmt::format(
          "no such serial port. Is the translator plugged in and powered? ({}; Windows: "
          "Device Manager > Ports)",
          present_ports());
    case EBUSY:
#if EWOULDBLOCK != EBUSY
    case EWOULDBLOCK:
#endif
      return fmt::format(
          "port busy: another program (a terminal, another exercise, ModemManager) has it "
          "open; close it first (`fuser -v {}` shows who)",
          port);
    case EACCES:
    case EPERM:
      return "permission denied: your user may not use serial ports. Join the dialout "
             "group: `sudo usermod -aG dialout $USER`, then log out and back in (check "
             "with `groups`)";
    default:
      return fmt::format("cannot open: {}", std::strerror(errno_value));
  }
}

struct SerialTransport::Impl {
  asio::io_context io;
  asio::serial_port port{io};
};

SerialTransport::SerialTransport(std::string port, SerialOptions options)
    : name_(std::move(port)), impl_(std::make_unique<Impl>()) {
#ifdef _WIN32
  const bool windows = true;
#else
  const bool windows = false;
#endif
  const std::string path = serial_device_path(name_, windows);
#ifndef _WIN32
  if (options.exclusive) {
    // flock and TIOCEXCL below only stop programs that ask for them: a terminal that
    // opened the port plainly (and any root process) would share the line unseen.
    const std::vector<PortHolder> holders = processes_holding(path);
    if (!holders.empty() && !options.force) {
      throw TransportError(at(name_), fmt::format("port busy: {} has it open; close that program first "
                                                  "(or pass --force to share the line anyway)",
                                                  describe(holders)));
    }
    shared_with_ = describe(holders);
  }
#endif
  boost::system::error_code ec;
#ifndef _WIN32
  // Opened here, close-on-exec from the start, and handed to Asio: Asio's own open()
  // leaves the descriptor inheritable, and a child (ffmpeg, a plot script) would hold
  // the port open after this program ended.
  const int opened = ::open(path.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (opened < 0) {
    ec.assign(errno, boost::system::system_category());
  } else {
    impl_->port.assign(opened, ec);
    if (ec) ::close(opened);
  }
#else
  impl_->port.open(path, ec);
#endif
  if (ec) {
    const int code = ec.default_error_condition().value();
#ifdef _WIN32
    // Windows reports a port held by another program as "access denied".
    if (ec == boost::system::errc::permission_denied) {
      throw TransportError(at(name_), "port busy or access denied: another program has it open");
    }
#endif
    throw TransportError(at(name_), serial_open_advice(name_, code));
  }
#ifndef _WIN32
  const int fd = impl_->port.native_handle();
  if (options.exclusive) {
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0 && !options.force) {
      const int err = errno;
      throw TransportError(at(name_), serial_open_advice(name_, err == EWOULDBLOCK ? EBUSY : err));
    }
    ::ioctl(fd, TIOCEXCL);  // best effort: refuses other non-root opens with EBUSY
  }
  termios tio{};
  if (::tcgetattr(fd, &tio) == 0) {
    ::cfmakeraw(&tio);
    tio.c_cflag |= CLOCAL | CREAD;
    ::tcsetattr(fd, TCSANOW, &tio);
  }
#endif
  using sp = asio::serial_port_base;
  try {
    impl_->port.set_option(sp::baud_rate(options.baud_rate));
    impl_->port.set_option(sp::character_size(8));
    impl_->port.set_option(sp::parity(sp::parity::none));
    impl_->port.set_option(sp::stop_bits(options.stop_bits == 2 ? sp::stop_bits::two : sp::stop_bits::one));
    impl_->port.set_option(sp::flow_control(sp::flow_control::none));
  } catch (const boost::system::system_error& e) {
    throw TransportError(at(name_), fmt::format("cannot configure {} baud 8N{}: {}", options.baud_rate,
                                                options.stop_bits == 2 ? 2 : 1, e.code().message()));
  }
}

SerialTransport::~SerialTransport() {
  boost::system::error_code ignored;
  impl_->port.close(ignored);
}

#ifndef _WIN32
// POSIX: plain poll(2) + read(2) / write(2) on the descriptor Asio opened (non-blocking).
// Asio's async_read_some + io_context::restart + run_for cost ~4 syscalls, a mutex round
// and a handler allocation per read, which is most of a stop-and-wait transaction's
// PC-side time at 115200 baud (bench_bus_cycle, bench/README.md).
namespace {
/// Waits for `events` on fd until `deadline`; false when the time ran out.
bool wait_for(int fd, short events, std::chrono::steady_clock::time_point deadline, short& revents) {
  for (;;) {
    const auto left = deadline - std::chrono::steady_clock::now();
    const long long ns = std::max<long long>(0, std::chrono::duration_cast<std::chrono::nanoseconds>(left).count());
    const timespec timeout{static_cast<time_t>(ns / 1'000'000'000), static_cast<long>(ns % 1'000'000'000)};
    pollfd p{fd, events, 0};
    const int rc = ::ppoll(&p, 1, &timeout, nullptr);
    if (rc > 0) {
      revents = p.revents;
      return true;
    }
    if (rc == 0) return false;
    if (errno != EINTR) {
      revents = POLLERR;
      return true;
    }
  }
}
std::chrono::steady_clock::time_point deadline_in(double ms) {
  return std::chrono::steady_clock::now() + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                                std::chrono::duration<double, std::milli>(std::max(ms, 0.0)));
}
}  // namespace

void SerialTransport::write(std::span<const std::uint8_t> bytes) {
  const int fd = impl_->port.native_handle();
  std::size_t done = 0;
  const auto deadline = deadline_in(2000.0);
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    const int err = n < 0 ? errno : EAGAIN;
    if (err == EINTR) continue;
    if (err == EAGAIN || err == EWOULDBLOCK) {
      short revents = 0;
      if (!wait_for(fd, POLLOUT, deadline, revents)) {
        throw TransportError(at(name_), "write failed: the line took no bytes for 2 s");
      }
      continue;
    }
    if (err == EIO || err == EPIPE || err == ENODEV || err == ENXIO) {
      throw HangupError(at(name_), fmt::format("write: the device hung up ({})", std::strerror(err)));
    }
    throw TransportError(at(name_), fmt::format("write failed: {}", std::strerror(err)));
  }
}

std::size_t SerialTransport::read_some(std::span<std::uint8_t> buffer, double timeout_ms) {
  if (buffer.empty()) return 0;
  const int fd = impl_->port.native_handle();
  const auto deadline = deadline_in(timeout_ms);
  for (;;) {
    short revents = 0;
    if (!wait_for(fd, POLLIN, deadline, revents)) return 0;
    const ssize_t n = ::read(fd, buffer.data(), buffer.size());
    if (n > 0) return static_cast<std::size_t>(n);
    if (n == 0) throw HangupError(at(name_), "read: the device hung up (end of file)");
    const int err = errno;
    if (err == EINTR) continue;
    if (err == EAGAIN || err == EWOULDBLOCK) {
      if ((revents & (POLLERR | POLLHUP | POLLNVAL)) == 0) continue;  // a spurious wake-up
      throw HangupError(at(name_), "read: the device hung up (poll reports an error)");
    }
    if (err == EIO || err == ENODEV || err == ENXIO) {
      throw HangupError(at(name_), fmt::format("read: the device hung up ({})", std::strerror(err)));
    }
    throw TransportError(at(name_), fmt::format("read failed: {}", std::strerror(err)));
  }
}
#else
void SerialTransport::write(std::span<const std::uint8_t> bytes) {
  boost::system::error_code ec;
  asio::write(impl_->port, asio::buffer(bytes.data(), bytes.size()), ec);
  if (!ec) return;
  if (is_hangup(ec)) {
    throw HangupError(at(name_), fmt::format("write: the device hung up ({})", ec.message()));
  }
  throw TransportError(at(name_), fmt::format("write failed: {}", ec.message()));
}

std::size_t SerialTransport::read_some(std::span<std::uint8_t> buffer, double timeout_ms) {
  if (buffer.empty()) return 0;
  boost::system::error_code result;
  std::size_t got = 0;
  bool done = false;
  impl_->port.async_read_some(asio::buffer(buffer.data(), buffer.size()),
                              [&](const boost::system::error_code& ec, std::size_t n) {
                                result = ec;
                                got = n;
                                done = true;
                              });
  impl_->io.restart();
  impl_->io.run_for(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double, std::milli>(std::max(timeout_ms, 0.0))));
  if (!done) {
    boost::system::error_code ignored;
    impl_->port.cancel(ignored);
    impl_->io.restart();
    impl_->io.run();  // runs the cancelled (or just completed) handler
  }
  if (got > 0) return got;
  if (!result || result == asio::error::operation_aborted) return 0;
  if (is_hangup(result)) {
    throw HangupError(at(name_), fmt::format("read: the device hung up ({})", result.message()));
  }
  throw TransportError(at(name_), fmt::format("read failed: {}", result.message()));
}
#endif

void SerialTransport::discard_input() {
#ifdef _WIN32
  ::PurgeComm(impl_->port.native_handle(), PURGE_RXCLEAR);
#else
  ::tcflush(impl_->port.native_handle(), TCIFLUSH);
#endif
}

}  // namespace dofbox
