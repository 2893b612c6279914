#include "dofbox/sim/pseudo_terminal.hpp"

#ifndef _WIN32
#include <cerrno>
#include <cstring>

#include <fcntl.h>
#include <stdlib.h>
#include <termios.h>
#include <unistd.h>

#include <fmt/format.h>
#endif

#include "dofbox/bus/bus_errors.hpp"

namespace dofbox {

#ifndef _WIN32
PseudoTerminal::PseudoTerminal() {
  // posix_openpt with O_CLOEXEC rather than openpty(): no moment in which a child
  // started by another thread (the video's ffmpeg) could inherit either end.
  auto fail = [](const char* what) {
    throw TransportError(BusLocation{"pty", {}, {}}, fmt::format("{} failed: {}", what, std::strerror(errno)));
  };
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (master < 0) fail("posix_openpt");
  char name[256] = {};
  if (::grantpt(master) != 0 || ::unlockpt(master) != 0 || ::ptsname_r(master, name, sizeof name) != 0) {
    const int e = errno;
    ::close(master);
    errno = e;
    fail("grantpt/unlockpt/ptsname");
  }
  // Raw 115200 on both ends; the slave is opened once to set its line discipline.
  const int slave = ::open(name, O_RDWR | O_NOCTTY | O_CLOEXEC);
  if (slave < 0) {
    const int e = errno;
    ::close(master);
    errno = e;
    fail("opening the pty's slave");
  }
  termios tio{};
  if (::tcgetattr(slave, &tio) == 0) {
    ::cfmakeraw(&tio);
    tio.c_cflag |= CLOCAL | CREAD;
    ::cfsetispeed(&tio, B115200);
    ::cfsetospeed(&tio, B115200);
    ::tcsetattr(slave, TCSANOW, &tio);
  }
  termios master_tio{};
  if (::tcgetattr(master, &master_tio) == 0) {
    ::cfmakeraw(&master_tio);
    ::tcsetattr(master, TCSANOW, &master_tio);
  }
  ::close(slave);
  master_fd_ = master;
  slave_path_ = name;
}

PseudoTerminal::~PseudoTerminal() { close_master(); }

void PseudoTerminal::close_master() {
  if (master_fd_ >= 0) {
    ::close(master_fd_);
    master_fd_ = -1;
  }
}
#else
PseudoTerminal::PseudoTerminal() {
  throw TransportError(BusLocation{"pty", {}, {}}, "pseudo-terminals need a POSIX system");
}
PseudoTerminal::~PseudoTerminal() = default;
void PseudoTerminal::close_master() {}
#endif

}  // namespace dofbox
