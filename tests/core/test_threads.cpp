// The thread governor's choices (core/threads.hpp), fed step times instead of timing steps.
#include <gtest/gtest.h>

#include "core/threads.hpp"

namespace boomsph {
namespace {

// `steps` steps, each taking seconds_with(threads) seconds; returns how many ran with 2 threads.
template <class F>
long run(ThreadGovernor& g, long steps, F&& seconds_with) {
  long with_two = 0;
  for (long k = 0; k < steps; ++k) {
    g.before_step();
    with_two += g.threads() == 2;
    g.record(seconds_with(g.threads()));
  }
  return with_two;
}

TEST(ThreadGovernor, KeepsTwoThreadsWhenTheyAreFaster) {
  ThreadGovernor g;
  g.set_max(2);
  const long two = run(g, 2000, [](int n) { return n == 2 ? 1.0e-3 : 1.7e-3; });
  EXPECT_EQ(g.threads(), 2);
  // the looks at one thread: windows of 30 steps, ever rarer
  EXPECT_GT(two, 2000 - 4 * (ThreadGovernor::kWindow + 1));
}

TEST(ThreadGovernor, LooksAtOneThreadEndEarlyWhenItIsSlower) {
  ThreadGovernor g;
  g.set_max(2);
  // one thread 1.4 times slower than two (the paper's case on a quiet 2-core machine): each look
  // at one thread ends after its first kGiveUpSteps timed steps (plus the untimed one)
  const long two = run(g, 2000, [](int n) { return n == 2 ? 1.0e-3 : 1.4e-3; });
  EXPECT_EQ(g.threads(), 2);
  const long looks = 6;  // at waits of 40, 80, 160, 320, 640, 1280 at most
  EXPECT_GE(two, 2000 - looks * (ThreadGovernor::kGiveUpSteps + 1));
}

TEST(ThreadGovernor, DropsToOneThreadWhenACoreIsBusy) {
  ThreadGovernor g;
  g.set_max(2);
  // two threads three times slower than one (a core taken by another process)
  const long two = run(g, 3000, [](int n) { return n == 2 ? 3.0e-3 : 1.0e-3; });
  EXPECT_EQ(g.threads(), 1);
  // the first 40 steps and the first window at two threads, then each look back at two ends
  // after the first kGiveUpSteps timed steps (plus the untimed one)
  const long looks = 2;  // looks at two threads in 3000 steps: the first 1000 steps after the drop, the next 2000 later
  EXPECT_LE(two, 40 + ThreadGovernor::kWindow + 1 + looks * (ThreadGovernor::kGiveUpSteps + 1));
}

TEST(ThreadGovernor, OneThreadNeverLooks) {
  ThreadGovernor g;
  g.set_max(1);
  EXPECT_EQ(run(g, 500, [](int) { return 1.0e-3; }), 0);
  EXPECT_EQ(g.threads(), 1);
}

}  // namespace
}  // namespace boomsph
