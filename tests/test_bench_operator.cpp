// A person at the bench: answers read from a real pipe (as from a terminal), the
// keep-alive running while the prompt waits, end of input named with the question,
// numbers parsed strictly (a refused answer is asked again, the reason given).
#include "dofbox/lab/bench_operator.hpp"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <istream>
#include <sstream>
#include <thread>

#include <ext/stdio_filebuf.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dofbox/base/errors.hpp"

namespace dofbox {
namespace {

using ::testing::HasSubstr;

TEST(PersonOperator, TheKeepAliveTicksWhileAPromptWaitsAndStopsWhenItIsAnswered) {
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  __gnu_cxx::stdio_filebuf<char> buffer(fds[0], std::ios::in);
  std::istream in(&buffer);
  std::ostringstream out;
  PersonOperator person(in, out, false);
  std::atomic<int> ticks{0};
  person.set_keep_alive([&] { ++ticks; }, 0.01);
  std::thread typist([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
    const char answer[] = "7.5\n";
    EXPECT_EQ(::write(fds[1], answer, sizeof answer - 1), static_cast<ssize_t>(sizeof answer - 1));
  });
  const double value = person.ask_number("repetition 1: distance moved (one period) [cm]", "cm");
  typist.join();
  EXPECT_DOUBLE_EQ(value, 7.5);
  const int at_answer = ticks.load();
  EXPECT_GE(at_answer, 3) << "the watchdogs were not refreshed while the person typed";
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(ticks.load(), at_answer) << "the keep-alive went on after the prompt (the bus is the program's again)";
  ::close(fds[1]);
}

TEST(PersonOperator, ABusErrorOfTheKeepAliveIsThrownWhenThePromptReturns) {
  std::ostringstream out;
  // The answer comes 50 ms late, after many ticks: the first one's error must come out.
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  __gnu_cxx::stdio_filebuf<char> buffer(fds[0], std::ios::in);
  std::istream slow(&buffer);
  PersonOperator waiting(slow, out, false);
  waiting.set_keep_alive([] { throw Error("0x12: no reply"); }, 0.001);
  std::thread typist([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    EXPECT_EQ(::write(fds[1], "\n", 1), 1);
  });
  try {
    waiting.wait_for_operator("Mass in place");
    ADD_FAILURE() << "the keep-alive's bus error was lost";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("no reply"));
  }
  typist.join();
  ::close(fds[1]);
}

TEST(PersonOperator, EndOfInputNamesTheQuestion) {
  std::istringstream in("");
  std::ostringstream out;
  PersonOperator person(in, out, false);
  try {
    person.ask_number("distance moved forwards [cm]", "cm");
    ADD_FAILURE() << "no error at end of input";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("end of input while asking for: distance moved forwards [cm]"));
  }
  try {
    person.wait_for_operator("Mass in place");
    ADD_FAILURE() << "no error at end of input";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("end of input while asking for: Mass in place"));
  }
}

TEST(PersonOperator, AnAnswerThatIsNoPlainNumberIsAskedAgainWithTheReason) {
  std::istringstream in("0x1p3\n1e-400\n 7.5 \n");
  std::ostringstream out;
  PersonOperator person(in, out, false);
  EXPECT_DOUBLE_EQ(person.ask_number("time taken on the stopwatch [s]", "s"), 7.5);
  EXPECT_THAT(out.str(), HasSubstr("'0x1p3' is hexadecimal"));
  EXPECT_THAT(out.str(), HasSubstr("'1e-400' is too small to be told from 0 (underflow)"));
}

}  // namespace
}  // namespace dofbox
