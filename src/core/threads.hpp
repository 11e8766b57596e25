#pragma once
// How many OpenMP threads the steps use. Every pass gives the same bits with any number of
// threads, so the number can change during a run without changing its result; the governor
// uses that. On a machine whose cores are shared with other work (another run, a sweep's other
// jobs, a user's compile), a thread that loses its core holds up every barrier of the step, and
// T threads can be much slower than fewer. Now and then the governor times a few steps with one
// thread less (or, after it dropped one, with one more) and keeps the faster; when the choice
// stands it waits twice as long before it looks again, so on a quiet machine it costs well under
// a percent, and after a switch it waits kWaitAfterSwitch steps (a busy core stays busy for
// seconds). A look at a count that is clearly slower (by a fifth, over at least 5 steps) ends
// early, so that a look costs a few slow steps, not a whole window: a busy core makes two threads
// slower than one, and on a quiet machine one thread is slower than two.
#include <chrono>

namespace boomsph {

class ThreadGovernor {
public:
  /// Use at most `max_threads` (<= 0: OpenMP's default).
  void set_max(int max_threads) { max_ = max_threads; }
  /// Call around every step.
  void before_step();
  void after_step();
  /// after_step with the step's wall time given (s): what after_step does with the time it took.
  void record(double step_seconds);
  int threads() const { return current_; }
  /// Steps timed in a window (each count's first step after a change is not timed).
  static constexpr long kWindow = 30;
  /// A look ends early once this many steps of the other count took kGiveUp times the current's.
  static constexpr long kGiveUpSteps = 5;
  static constexpr double kGiveUp = 1.2;
  /// Steps before the first look back after a switch to the other count.
  static constexpr long kWaitAfterSwitch = 1000;

private:
  enum class Phase { Start, Settled, TimeCurrent, TimeOther };
  int max_ = 0, current_ = 0, other_ = 0;
  Phase phase_ = Phase::Start;
  long wait_ = 40, counter_ = 0;  // steps until the next look, and the steps of the current phase
  double sum_current_ = 0, sum_other_ = 0;
  std::chrono::steady_clock::time_point t0_;
  void use(int n);
};

}  // namespace boomsph
