#pragma once
// The bisection of `boomsph critical`, without I/O: the values to run each round and the bracket
// their verdicts leave. The command runs the values (several at once with --jobs), prints and
// writes critical.json; this says which values come next and what the answer is.
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace boomsph {

/// A bracket [lo, hi] (lo contained, hi failed) narrowed round by round. The first round runs lo
/// and hi; each later round runs `points` values spaced evenly inside the bracket (plain
/// bisection for one). Values are rounded as sweep_value_text writes them (the runs' names), and
/// a value is never asked twice. Verdicts: +1 failed, 0 contained, -1 none (RunOutcome::sign).
class Bisection {
 public:
  /// One round: the values it ran (rounded, in order) and the bracket after it.
  struct Round {
    std::vector<double> values;
    double lo = 0, hi = 0;
  };

  Bisection(double lo, double hi, double tol, int points = 1);

  /// No more rounds: converged, no bracket at the start, a value with no verdict, a bracket that
  /// cannot narrow (values rounded onto its ends), or stop() called.
  bool finished() const { return finished_; }
  /// This round's values (lo and hi first), rounded; empty when finished.
  const std::vector<double>& values() const { return values_; }
  /// Those of values() without a verdict yet, each once, in order: the runs to make.
  std::vector<double> needed() const;
  /// The verdicts of needed(), in its order: the round is decided, the next one set up.
  void record(const std::vector<int>& verdicts);
  /// No more rounds (e.g. on a signal); the bracket stays the last one found.
  void stop();

  /// The bracket: after the first round the last contained and the first failed value.
  double lo() const { return lo_; }
  double hi() const { return hi_; }
  double critical() const { return 0.5 * (lo_ + hi_); }
  /// lo contained and hi failed (known after the first round)
  bool bracketed() const { return bracketed_; }
  /// Bracketed, no value without a verdict met, and the bracket at most tol wide.
  bool converged() const;
  /// No value above the first failed one of a round was contained.
  bool monotone() const { return monotone_; }
  /// The first value whose verdict was none (it stopped the bisection), if any.
  std::optional<double> undecided() const { return undecided_; }
  /// The rounds after the first that narrowed the bracket.
  int narrowed() const { return narrowed_; }
  /// Runs asked for (values with a verdict).
  int evaluations() const { return static_cast<int>(verdicts_.size()); }
  bool known(double v) const;
  /// The verdict at v (a value that has one). Throws std::out_of_range otherwise.
  int verdict(double v) const;
  /// Every round recorded, the first (lo, hi) included.
  const std::vector<Round>& history() const { return history_; }

 private:
  void next_round();
  double tol_;
  int points_;
  double lo_, hi_;
  bool finished_ = false, bracketed_ = false, monotone_ = true;
  std::optional<double> undecided_;
  int narrowed_ = 0;
  std::vector<double> values_;
  std::map<std::string, int> verdicts_;  // by value text
  std::vector<Round> history_;
};

/// Rounds after the first (lo and hi) that a bisection with `points` values a round is expected
/// to take: each divides the bracket by points + 1 until it is at most tol wide.
int bisection_rounds(double lo, double hi, double tol, int points);

}  // namespace boomsph
