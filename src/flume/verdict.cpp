#include "flume/verdict.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>

#include <fmt/format.h>

namespace boomsph {

void Verdict::mark_unfinished(const std::string& how) {
  status = how;
  kind = VerdictKind::NoVerdict;
  reason = NoVerdictReason::NotFinished;
}

const char* verdict_key(VerdictKind k) {
  switch (k) {
    case VerdictKind::Failed: return "failed";
    case VerdictKind::Held: return "held";
    case VerdictKind::NoVerdict: return "no_verdict";
  }
  return "no_verdict";
}

bool verdict_kind_of_key(const std::string& key, VerdictKind& k) {
  for (VerdictKind c : {VerdictKind::Failed, VerdictKind::Held, VerdictKind::NoVerdict})
    if (key == verdict_key(c)) {
      k = c;
      return true;
    }
  return false;
}

std::string failure_mode_words(const std::vector<std::string>& modes) {
  std::vector<std::string> w;
  for (const auto& m : modes) {
    if (m == "critical_accumulation") w.push_back("critical accumulation");
    else if (m == "splash_over") w.push_back("splash-over");
    else {
      std::string s = m;
      std::replace(s.begin(), s.end(), '_', ' ');
      w.push_back(s);
    }
  }
  std::string out;
  for (std::size_t i = 0; i < w.size(); ++i) {
    if (i > 0) out += i + 1 == w.size() ? " and " : ", ";
    out += w[i];
  }
  return out;
}

namespace {

std::string percent(double f) { return fmt::format("{:.1f}%", 100.0 * f); }
std::string threshold_text(double thr) { return fmt::format("{:.3g}%", 100.0 * thr); }
std::string rate_text(double r) { return fmt::format("{:.3g} m²/s", r); }
std::string window_text(double w) { return fmt::format("{:.3g} s", w); }

}  // namespace

std::string verdict_words(const Verdict& v) {
  const bool ef_known = std::isfinite(v.escaped_fraction);
  const std::string lost = ef_known ? percent(v.escaped_fraction) + " of the released oil escaped" : std::string();
  switch (v.kind) {
    case VerdictKind::Failed: {
      if (v.status == "unstable" && v.rule == "loss_rate")
        return fmt::format("the boom failed: the net oil loss rate had stayed above {} for {} (first loss) when the "
                           "run went unstable{}",
                           rate_text(v.first_loss_rate), window_text(v.window), ef_known ? "; " + lost : std::string());
      if (v.status == "unstable")
        return fmt::format("the boom failed: {} of the released oil had escaped, more than the {} threshold, when the "
                           "run went unstable",
                           ef_known ? percent(v.escaped_fraction) : std::string("more"), threshold_text(v.threshold));
      std::string s = "the boom failed";
      if (std::isfinite(v.failure_time)) s += fmt::format(" at t = {:.2f} s", v.failure_time);
      s += v.modes.empty() ? std::string(" (mode not named)") : " by " + failure_mode_words(v.modes);
      const bool submerged_only = v.modes.size() == 1 && v.modes[0] == "submergence";
      if (v.rule == "loss_rate" && !submerged_only) {
        s += fmt::format(": the net oil loss rate stayed above {} for {} (first loss)", rate_text(v.first_loss_rate),
                         window_text(v.window));
        if (std::isfinite(v.gross_loss_time))
          s += fmt::format("; gross loss (above {}) at t = {:.2f} s", rate_text(v.gross_loss_rate), v.gross_loss_time);
      }
      if (ef_known) s += "; " + lost;
      return s;
    }
    case VerdictKind::Held: {
      if (v.rule == "loss_rate") {
        std::string s = "the boom held the oil: ";
        s += std::isfinite(v.max_loss_rate) ? fmt::format("the net loss rate peaked at {}", rate_text(std::max(0.0, v.max_loss_rate)))
                                            : std::string("the net loss rate stayed");
        s += fmt::format(", below first loss ({} for {})", rate_text(v.first_loss_rate), window_text(v.window));
        if (ef_known) s += "; " + lost;
        return s;
      }
      std::string s = "the boom held the oil: " + (ef_known ? lost : std::string("no escaped fraction recorded"));
      const bool forgiven = ef_known && v.escaped_fraction > v.threshold && std::isfinite(v.escaped_in_transient) &&
                            v.escaped_in_transient > 0;
      if (forgiven) {
        s += fmt::format(", {} during the initial transient", percent(v.escaped_in_transient));
        if (std::isfinite(v.transient_end)) s += fmt::format(" (to t = {:.2f} s)", v.transient_end);
        s += fmt::format(", of which up to {} is forgiven", threshold_text(v.threshold));
      } else {
        s += fmt::format(" (it fails beyond {} after the initial transient)", threshold_text(v.threshold));
      }
      return s;
    }
    case VerdictKind::NoVerdict: break;
  }
  switch (v.reason) {
    case NoVerdictReason::NoContact: return std::string(kNoContactVerdict) + (ef_known ? "; " + lost : std::string());
    case NoVerdictReason::UnstableEarly:
      if (v.rule == "loss_rate")
        return fmt::format("no verdict: the run went unstable before first loss (a net loss rate above {} for {}){}",
                           rate_text(v.first_loss_rate), window_text(v.window), ef_known ? "; " + lost : std::string());
      return fmt::format("no verdict: the run went unstable with {} of the released oil escaped, not more than the {} "
                         "threshold",
                         ef_known ? percent(v.escaped_fraction) : std::string("an unknown part"),
                         threshold_text(v.threshold));
    case NoVerdictReason::NotFinished: break;
  }
  if (v.status == "interrupted") return "no verdict: the run was stopped before it finished";
  if (v.status == "error") return "no verdict: the run ended with an error";
  if (v.status == "missing") return "no verdict: the run has no result";
  return "no verdict: the run has not finished (" + v.status + ")";
}

std::string tow_words(const Verdict& v) {
  if (v.tow_complete != 0) return "";
  std::string s = "the tow is not complete";
  if (std::isfinite(v.boom_x)) {
    s += fmt::format(": {} at x = {:.3g} m, before boom.x_end", v.boom_lost ? "the boom sank to the flume bottom"
                                                                           : "the run ended with the boom",
                     v.boom_x);
    if (std::isfinite(v.boom_x_end)) s += fmt::format(" = {:.3g} m", v.boom_x_end);
  } else if (v.boom_lost) {
    s += ": the boom sank to the flume bottom before boom.x_end";
  }
  if (v.held()) s += ", so the verdict is for a shorter tow";
  return s;
}

std::string as_sentence(std::string clause) {
  if (clause.empty()) return clause;
  clause[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(clause[0])));
  if (clause.back() != '.') clause += '.';
  return clause;
}

}  // namespace boomsph
