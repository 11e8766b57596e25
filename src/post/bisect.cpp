// The bisection of `boomsph critical` (bisect.hpp).
#include "post/bisect.hpp"

#include <algorithm>
#include <stdexcept>

#include "post/sweep.hpp"

namespace boomsph {

namespace {

double rounded(double v) { return std::stod(sweep_value_text(v)); }
bool wider(double lo, double hi, double tol) { return hi - lo > tol * (1 + 1e-9); }

}  // namespace

Bisection::Bisection(double lo, double hi, double tol, int points)
    : tol_(tol), points_(std::max(1, points)), lo_(rounded(lo)), hi_(rounded(hi)) {
  values_ = {lo_, hi_};
}

bool Bisection::known(double v) const { return verdicts_.count(sweep_value_text(v)) > 0; }

int Bisection::verdict(double v) const { return verdicts_.at(sweep_value_text(v)); }

std::vector<double> Bisection::needed() const {
  std::vector<double> out;
  std::vector<std::string> seen;
  for (double v : values_) {
    const std::string t = sweep_value_text(v);
    if (verdicts_.count(t) || std::find(seen.begin(), seen.end(), t) != seen.end()) continue;
    seen.push_back(t);
    out.push_back(v);
  }
  return out;
}

void Bisection::stop() {
  finished_ = true;
  values_.clear();
}

bool Bisection::converged() const { return bracketed_ && !undecided_ && !wider(lo_, hi_, tol_); }

void Bisection::record(const std::vector<int>& verdicts) {
  if (finished_) throw std::logic_error("Bisection::record: the bisection is finished");
  const std::vector<double> need = needed();
  if (verdicts.size() != need.size()) throw std::invalid_argument("Bisection::record: one verdict a needed value");
  for (std::size_t i = 0; i < need.size(); ++i) verdicts_[sweep_value_text(need[i])] = verdicts[i];
  const std::vector<double> pts = values_;
  if (history_.empty()) {  // the first round: lo and hi
    bracketed_ = verdict(lo_) == 0 && verdict(hi_) == 1;
    history_.push_back({pts, lo_, hi_});
    if (!bracketed_) return stop();
    return next_round();
  }
  // the bracket's new top: the first failed value; a value with no verdict before it stops
  double new_hi = hi_;
  for (double p : pts) {
    const int v = verdict(p);
    if (v < 0 && !undecided_) undecided_ = p;
    if (v == 1) {
      new_hi = p;
      break;
    }
  }
  if (undecided_) {
    history_.push_back({pts, lo_, hi_});
    return stop();
  }
  double new_lo = lo_;
  for (double p : pts)
    if (p < new_hi && verdict(p) == 0) new_lo = std::max(new_lo, p);
  for (double p : pts)
    if (p > new_hi && verdict(p) == 0) monotone_ = false;
  if (new_hi == hi_ && new_lo == lo_) {  // the values rounded onto the bracket's ends
    history_.push_back({pts, lo_, hi_});
    return stop();
  }
  lo_ = new_lo, hi_ = new_hi;
  ++narrowed_;
  history_.push_back({pts, lo_, hi_});
  next_round();
}

void Bisection::next_round() {
  values_.clear();
  if (!wider(lo_, hi_, tol_)) return stop();
  for (int k = 1; k <= points_; ++k) values_.push_back(rounded(lo_ + (hi_ - lo_) * k / (points_ + 1)));
}

int bisection_rounds(double lo, double hi, double tol, int points) {
  int n = 0;
  for (double w = hi - lo; wider(0, w, tol); w /= std::max(1, points) + 1) ++n;
  return n;
}

}  // namespace boomsph
