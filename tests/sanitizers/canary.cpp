// A program with one deliberate bug per mode, built only in a sanitized build
// (-DDOFBOX_SANITIZE=...): the tests sanitizers.catches_* run it and pass only when the
// sanitizer names the bug. So every sanitized run of the suite (scripts/check.sh
// --sanitize, CI) shows that the sanitizers are really compiled in, linked and fatal,
// rather than trusting a flag (issue 15: "a deliberately planted out-of-bounds read or
// signed overflow makes the sanitized run fail").
//
//   sanitizer_canary heap-overflow | signed-overflow | leak
#include <climits>
#include <cstdio>
#include <cstring>
#include <vector>

namespace {

// volatile: the optimiser must not see the index or the operand and fold the bug away.
volatile int one = 1;

int read_past_the_end() {
  std::vector<int> v(4, 7);
  const int* data = v.data();
  return data[v.size() - 1 + static_cast<std::size_t>(one)];  // v[4]: one past the heap block
}

int overflow_a_signed_int() {
  int big = INT_MAX;
  return big + one;  // INT_MAX + 1: undefined behaviour
}

int leak_blocks() {
  // Each block's only pointer is overwritten by the next one's: LeakSanitizer reports
  // them at exit. Eight, because a stale copy of the last pointer may survive in a
  // register or a stack slot the leak check scans.
  int value = 0;
  for (int i = 0; i < 8; ++i) {
    int* lost = new int[16];
    lost[0] = one;
    value += lost[0];
  }
  return value;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: sanitizer_canary heap-overflow | signed-overflow | leak\n");
    return 2;
  }
  if (std::strcmp(argv[1], "heap-overflow") == 0) return read_past_the_end() == 7 ? 0 : 3;
  if (std::strcmp(argv[1], "signed-overflow") == 0) return overflow_a_signed_int() < 0 ? 0 : 3;
  if (std::strcmp(argv[1], "leak") == 0) return leak_blocks() == 8 ? 0 : 3;
  std::fprintf(stderr, "sanitizer_canary: unknown mode '%s' (heap-overflow, signed-overflow, leak)\n", argv[1]);
  return 2;
}
