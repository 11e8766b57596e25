#include "core/threads.hpp"

#include <omp.h>

#include <algorithm>

namespace boomsph {

void ThreadGovernor::use(int n) {
  current_ = n;
  omp_set_num_threads(n);
}

void ThreadGovernor::before_step() {
  if (phase_ == Phase::Start) {
    if (max_ <= 0) max_ = omp_get_max_threads();
    use(max_);
    phase_ = Phase::Settled;
    counter_ = 0;
  }
  t0_ = std::chrono::steady_clock::now();
}

void ThreadGovernor::after_step() {
  if (max_ <= 1) return;
  record(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count());
}

void ThreadGovernor::record(double dt) {
  if (max_ <= 1) return;
  ++counter_;
  switch (phase_) {
    case Phase::Start:
    case Phase::Settled:
      if (counter_ >= wait_) {
        phase_ = Phase::TimeCurrent;
        counter_ = 0;
        sum_current_ = 0;
      }
      break;
    case Phase::TimeCurrent:
      // the first step after a change is not timed (threads wake up, caches move)
      if (counter_ > 1) sum_current_ += dt;
      if (counter_ > kWindow) {
        other_ = current_ < max_ ? current_ + 1 : current_ - 1;
        const int keep = current_;
        use(other_);
        other_ = keep;  // what to return to
        phase_ = Phase::TimeOther;
        counter_ = 0;
        sum_other_ = 0;
      }
      break;
    case Phase::TimeOther:
      if (counter_ > 1) sum_other_ += dt;
      if (const long timed = counter_ - 1; timed >= kGiveUpSteps && timed < kWindow &&
                                            sum_other_ > kGiveUp * sum_current_ * static_cast<double>(timed) / kWindow) {
        // clearly slower already: back to the current count, and look again later
        use(other_);
        wait_ = std::min(wait_ * 2, 12800L);
        phase_ = Phase::Settled;
        counter_ = 0;
        break;
      }
      if (counter_ > kWindow) {
        // keep the new count if it was clearly faster (5%), else go back and look again later
        if (sum_other_ < 0.95 * sum_current_) {
          wait_ = kWaitAfterSwitch;
        } else {
          use(other_);
          wait_ = std::min(wait_ * 2, 12800L);
        }
        phase_ = Phase::Settled;
        counter_ = 0;
      }
      break;
  }
}

}  // namespace boomsph
