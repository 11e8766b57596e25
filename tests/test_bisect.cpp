// The bisection of `boomsph critical` (post/bisect.hpp) on verdicts known in advance.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "post/bisect.hpp"
#include "post/sweep.hpp"

using namespace boomsph;

namespace {

// Drive a bisection to its end with verdict(v) for each value asked, counting the asks and
// failing if a value is asked twice.
struct Driver {
  explicit Driver(std::function<int(double)> f) : verdict(std::move(f)) {}
  std::function<int(double)> verdict;
  std::vector<std::vector<double>> batches;
  std::set<std::string> asked;
  void run(Bisection& b) {
    int guard = 0;
    while (!b.finished() && ++guard < 1000) {
      const std::vector<double> need = b.needed();
      batches.push_back(need);
      std::vector<int> v;
      for (double x : need) {
        EXPECT_TRUE(asked.insert(sweep_value_text(x)).second) << "asked twice: " << x;
        v.push_back(verdict(x));
      }
      b.record(v);
    }
    EXPECT_TRUE(b.finished());
  }
  int asks() const { return static_cast<int>(asked.size()); }
};

int step_at(double threshold, double v) { return v >= threshold ? 1 : 0; }

}  // namespace

TEST(Bisect, FindsAStepsThresholdWithinTol) {
  const double threshold = 0.6137, tol = 0.01;
  Bisection b(0.1, 1.0, tol);
  Driver d{[&](double v) { return step_at(threshold, v); }};
  d.run(b);
  EXPECT_TRUE(b.bracketed());
  EXPECT_TRUE(b.converged());
  EXPECT_TRUE(b.monotone());
  EXPECT_FALSE(b.undecided());
  EXPECT_LT(b.lo(), threshold);
  EXPECT_GE(b.hi(), threshold);
  EXPECT_LE(b.hi() - b.lo(), tol * (1 + 1e-9));
  EXPECT_NEAR(b.critical(), threshold, tol / 2);
  EXPECT_EQ(b.verdict(b.lo()), 0);
  EXPECT_EQ(b.verdict(b.hi()), 1);
  // lo and hi, then one value a round, each halving the bracket: 0.9 / 2^7 < 0.01 < 0.9 / 2^6
  EXPECT_EQ(bisection_rounds(0.1, 1.0, tol, 1), 7);
  EXPECT_EQ(b.narrowed(), 7);
  EXPECT_EQ(b.evaluations(), 2 + 7);
  EXPECT_EQ(d.asks(), 9);
  ASSERT_EQ(b.history().size(), 8u);
  EXPECT_EQ(b.history()[0].values, (std::vector<double>{0.1, 1.0}));
  EXPECT_EQ(b.history()[1].values, (std::vector<double>{0.55}));  // the middle first
  EXPECT_DOUBLE_EQ(b.history()[1].lo, 0.55);
  EXPECT_DOUBLE_EQ(b.history()[1].hi, 1.0);
  for (std::size_t k = 1; k < b.history().size(); ++k) {  // each round narrows the bracket
    EXPECT_GE(b.history()[k].lo, b.history()[k - 1].lo);
    EXPECT_LE(b.history()[k].hi, b.history()[k - 1].hi);
    EXPECT_LT(b.history()[k].hi - b.history()[k].lo, b.history()[k - 1].hi - b.history()[k - 1].lo);
  }
}

TEST(Bisect, SeveralValuesARound) {
  const double threshold = 0.6137, tol = 0.01;
  Bisection b(0.1, 1.0, tol, 3);
  Driver d{[&](double v) { return step_at(threshold, v); }};
  d.run(b);
  EXPECT_TRUE(b.converged());
  EXPECT_LT(b.lo(), threshold);
  EXPECT_GE(b.hi(), threshold);
  // three values a round divide the bracket by four: 0.9 / 4^4 < 0.01 < 0.9 / 4^3
  EXPECT_EQ(bisection_rounds(0.1, 1.0, tol, 3), 4);
  EXPECT_EQ(b.narrowed(), 4);
  EXPECT_EQ(b.evaluations(), 2 + 3 * 4);
  ASSERT_GE(d.batches.size(), 2u);
  EXPECT_EQ(d.batches[1], (std::vector<double>{0.325, 0.55, 0.775}));
}

TEST(Bisect, NoBracketWhenLoFailsOrHiHolds) {
  {
    Bisection b(0.1, 1.0, 0.01);  // fails everywhere
    Driver d{[](double) { return 1; }};
    d.run(b);
    EXPECT_FALSE(b.bracketed());
    EXPECT_FALSE(b.converged());
    EXPECT_EQ(d.asks(), 2);  // lo and hi only
    EXPECT_DOUBLE_EQ(b.lo(), 0.1);
    EXPECT_DOUBLE_EQ(b.hi(), 1.0);
  }
  {
    Bisection b(0.1, 1.0, 0.01);  // holds everywhere
    Driver d{[](double) { return 0; }};
    d.run(b);
    EXPECT_FALSE(b.bracketed());
    EXPECT_FALSE(b.converged());
    EXPECT_EQ(d.asks(), 2);
  }
  {
    Bisection b(0.1, 1.0, 0.01);  // no verdict at hi
    Driver d{[](double v) { return v > 0.5 ? -1 : 0; }};
    d.run(b);
    EXPECT_FALSE(b.bracketed());
    EXPECT_EQ(d.asks(), 2);
  }
}

TEST(Bisect, AlreadyNarrowEnoughNeedsOnlyTheEnds) {
  Bisection b(0.5, 0.51, 0.02);
  Driver d{[](double v) { return step_at(0.505, v); }};
  d.run(b);
  EXPECT_TRUE(b.converged());
  EXPECT_EQ(b.evaluations(), 2);
  EXPECT_EQ(bisection_rounds(0.5, 0.51, 0.02, 1), 0);
}

TEST(Bisect, NoVerdictInsideStopsWithTheLastBracket) {
  Bisection b(0.1, 1.0, 0.01);
  // contained below 0.3, no verdict from 0.3 up to 0.7, failed above
  Driver d{[](double v) { return v < 0.3 ? 0 : v < 0.7 ? -1 : 1; }};
  d.run(b);
  ASSERT_TRUE(b.undecided());
  EXPECT_DOUBLE_EQ(*b.undecided(), 0.55);  // the first middle
  EXPECT_FALSE(b.converged());
  EXPECT_TRUE(b.bracketed());
  EXPECT_DOUBLE_EQ(b.lo(), 0.1);  // the bracket before that round
  EXPECT_DOUBLE_EQ(b.hi(), 1.0);
  EXPECT_EQ(b.narrowed(), 0);
  EXPECT_EQ(d.asks(), 3);
}

TEST(Bisect, ContainedAboveAFailureIsNotMonotone) {
  // three values a round: 0.325 fails, 0.55 holds, 0.775 fails: the bracket takes the first
  // failure and the run above it that held makes the verdicts not monotone
  Bisection b(0.1, 1.0, 0.01, 3);
  Driver d{[](double v) { return std::abs(v - 0.55) < 1e-9 || v < 0.2 ? 0 : 1; }};
  d.run(b);
  EXPECT_FALSE(b.monotone());
  ASSERT_GE(b.history().size(), 2u);
  EXPECT_DOUBLE_EQ(b.history()[1].lo, 0.1);
  EXPECT_DOUBLE_EQ(b.history()[1].hi, 0.325);
  EXPECT_TRUE(b.converged());
  EXPECT_LT(b.lo(), 0.2 + 0.01);
  EXPECT_GE(b.hi(), 0.2);
  // with a step everywhere it stays monotone
  Bisection m(0.1, 1.0, 0.01, 3);
  Driver dm{[](double v) { return step_at(0.2, v); }};
  dm.run(m);
  EXPECT_TRUE(m.monotone());
}

TEST(Bisect, ValuesAreRoundedAndNeverAskedTwice) {
  // the bracket narrower than the six digits of the run names: the middle rounds onto an end,
  // which already has its run: nothing new is asked and the bracket cannot narrow
  Bisection b(1.00001, 1.00002, 1e-7);
  Driver d{[](double v) { return step_at(1.000015, v); }};
  d.run(b);
  EXPECT_TRUE(b.bracketed());
  EXPECT_FALSE(b.converged());
  EXPECT_EQ(d.asks(), 2);
  ASSERT_EQ(d.batches.size(), 2u);
  EXPECT_TRUE(d.batches[1].empty());  // the round's value was known: reused, not run
  EXPECT_TRUE(b.known(1.000015));     // written with six digits, as one of the ends
  EXPECT_DOUBLE_EQ(b.lo(), 1.00001);
  EXPECT_DOUBLE_EQ(b.hi(), 1.00002);
  // two ends that are one value at six digits: run once
  Bisection one(1.0, 1.000001, 1e-9);
  EXPECT_EQ(one.needed().size(), 1u);
  // the values asked are the rounded ones (as the runs are named)
  Bisection r(0.1, 0.2, 0.01);
  EXPECT_EQ(r.needed(), (std::vector<double>{0.1, 0.2}));
  r.record({0, 1});
  ASSERT_EQ(r.needed().size(), 1u);
  EXPECT_EQ(r.needed()[0], std::stod(sweep_value_text(0.15)));
  EXPECT_THROW(r.record({0, 1}), std::invalid_argument);  // one verdict a needed value
}

TEST(Bisect, StopKeepsTheLastBracket) {
  Bisection b(0.1, 1.0, 0.01);
  b.record({0, 1});
  b.record({1});  // 0.55 failed
  b.stop();
  EXPECT_TRUE(b.finished());
  EXPECT_TRUE(b.values().empty());
  EXPECT_FALSE(b.converged());
  EXPECT_DOUBLE_EQ(b.lo(), 0.1);
  EXPECT_DOUBLE_EQ(b.hi(), 0.55);
  EXPECT_THROW(b.record({}), std::logic_error);
}
