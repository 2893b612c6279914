#include "dofbox/lab/keep_alive.hpp"

#include <pthread.h>
#include <signal.h>

#include <chrono>

namespace dofbox {

KeepAlive::KeepAlive(std::function<void()> tick, double period_s) : tick_(std::move(tick)), period_s_(period_s) {
  // The new thread inherits the signal mask: block Ctrl-C / SIGTERM for it only.
  sigset_t blocked;
  sigset_t previous;
  sigemptyset(&blocked);
  sigaddset(&blocked, SIGINT);
  sigaddset(&blocked, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &blocked, &previous);
  thread_ = std::thread([this] { run(); });
  pthread_sigmask(SIG_SETMASK, &previous, nullptr);
}

KeepAlive::~KeepAlive() {
  try {
    stop();
  } catch (...) {
    // The owner did not ask: a destructor cannot report it.
  }
}

void KeepAlive::run() {
  const auto period = std::chrono::duration<double>(period_s_);
  std::unique_lock lock(mutex_);
  while (!wake_.wait_for(lock, period, [this] { return stopping_; })) {
    lock.unlock();
    try {
      tick_();
    } catch (...) {
      lock.lock();
      error_ = std::current_exception();
      return;
    }
    lock.lock();
    ++ticks_;
  }
}

void KeepAlive::stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  std::exception_ptr error;
  {
    std::lock_guard lock(mutex_);
    std::swap(error, error_);
  }
  if (error) std::rethrow_exception(error);
}

long KeepAlive::ticks() const {
  std::lock_guard lock(mutex_);
  return ticks_;
}

}  // namespace dofbox
