// The keep-alive of a prompt: ticks from its own thread while it lives, none after
// stop(), a tick's error thrown by stop(), and Ctrl-C left to the owner's thread.
#include "dofbox/lab/keep_alive.hpp"

#include <signal.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>

#include <gtest/gtest.h>

#include "dofbox/base/interrupt.hpp"

namespace dofbox {
namespace {

TEST(KeepAlive, TicksEveryPeriodWhileItLivesAndNotAfterStop) {
  std::atomic<int> ticks{0};
  KeepAlive keep_alive([&] { ++ticks; }, 0.01);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  keep_alive.stop();
  const int at_stop = ticks.load();
  EXPECT_GE(at_stop, 5);   // 20 periods; a loaded machine may lose some
  EXPECT_LE(at_stop, 21);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(ticks.load(), at_stop);
  EXPECT_EQ(keep_alive.ticks(), at_stop);
}

TEST(KeepAlive, ATicksErrorEndsTheTicksAndIsThrownByStop) {
  std::atomic<int> ticks{0};
  KeepAlive keep_alive(
      [&] {
        if (++ticks == 2) throw std::runtime_error("bus: no reply from 0x10");
      },
      0.005);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(ticks.load(), 2);
  EXPECT_THROW(keep_alive.stop(), std::runtime_error);
  EXPECT_NO_THROW(keep_alive.stop());  // reported once
}

TEST(KeepAlive, CtrlCReachesTheOwnersThreadNotTheKeepAlives) {
  install_interrupt_handlers();
  clear_interrupt();
  std::atomic<bool> in_tick_thread_signal_blocked{false};
  KeepAlive keep_alive(
      [&] {
        sigset_t mask;
        pthread_sigmask(SIG_BLOCK, nullptr, &mask);
        in_tick_thread_signal_blocked = sigismember(&mask, SIGINT) == 1 && sigismember(&mask, SIGTERM) == 1;
      },
      0.005);
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  keep_alive.stop();
  EXPECT_TRUE(in_tick_thread_signal_blocked.load());
  sigset_t mine;
  pthread_sigmask(SIG_BLOCK, nullptr, &mine);
  EXPECT_EQ(sigismember(&mine, SIGINT), 0);  // the owner's mask is as it was
}

}  // namespace
}  // namespace dofbox
