#pragma once
// A run's verdict as data (failed, held or no verdict, and whether the tow is complete) and its
// one wording, which every output uses: the run's last lines, summary.json's `verdict`,
// report.html's banner, index.html, paper.md and paper.json, sweep.csv and critical.json
// (docs/model.md §4.6).
#include <limits>
#include <string>
#include <vector>

namespace boomsph {

enum class VerdictKind { Failed, Held, NoVerdict };

/// Why a run has no verdict.
enum class NoVerdictReason {
  NoContact,         // it finished, but the oil never reached the boom
  UnstableEarly,     // it went unstable before more than the threshold had escaped
  NotFinished,       // it was stopped, ended with an error, or left no result (Verdict::status says which)
};

/// The verdict of one run. Built from the live oil account (OilTracker::verdict) while a run
/// ends, and from summary.json (read_verdict) when a finished run is read back.
struct Verdict {
  static constexpr double kUnknown = std::numeric_limits<double>::quiet_NaN();

  VerdictKind kind = VerdictKind::NoVerdict;
  NoVerdictReason reason = NoVerdictReason::NoContact;  // for NoVerdict
  /// The run: "finished", "unstable" (exit 3), "interrupted", "error" or "missing".
  std::string status = "finished";
  double failure_time = kUnknown;  // when it failed (unknown for an unstable run read from its time series)
  std::vector<std::string> modes;  // how: summary.json's failure_mode names, e.g. "drainage"
  double escaped_fraction = kUnknown;      // of the released oil, behind the boom at the end
  double escaped_in_transient = kUnknown;  // of the released oil, crossed in the initial transient
  double transient_end = kUnknown;         // the end of the initial transient (s)
  double threshold = 0.05;                 // failure.threshold
  /// The rule the verdict was reached by: "loss_rate" or "escaped_fraction" (summary.json's
  /// failure_rule; a summary without it is from before the loss-rate rule: "escaped_fraction").
  std::string rule = "loss_rate";
  double first_loss_rate = 0.002;          // failure.first_loss_rate (m^2/s)
  double gross_loss_rate = 0.02;           // failure.gross_loss_rate (m^2/s)
  double window = 1.0;                     // failure.window (s)
  double gross_loss_time = kUnknown;       // when gross loss held (loss_rate; unknown: it did not)
  double max_loss_rate = kUnknown;         // the largest windowed net loss rate since the oil met the boom (m^2/s)
  bool oil_reached_boom = false;           // the boom met the oil (docs/model.md §4.2)
  /// 1: the boom reached boom.x_end; 0: the run ended before it did; -1: unknown, or a boom
  /// that is not towed.
  int tow_complete = -1;
  bool boom_lost = false;                  // the boom sank to the flume bottom (that ended the run)
  double boom_x = kUnknown;                // where the boom was at the end (m)
  double boom_x_end = kUnknown;            // boom.x_end (m)

  bool failed() const { return kind == VerdictKind::Failed; }
  bool held() const { return kind == VerdictKind::Held; }
  /// A run that did not finish (status says how) has no verdict, whatever it had reached.
  void mark_unfinished(const std::string& how);
};

/// "failed", "held" or "no_verdict": summary.json's `verdict`, sweep.csv's `verdict`, paper.json's
/// `verdict` and critical.json's `run_verdict`.
const char* verdict_key(VerdictKind k);
/// The kind named by verdict_key's text; false for any other text.
bool verdict_kind_of_key(const std::string& key, VerdictKind& k);

/// The verdict of a finished run in which the boom never met the oil.
inline constexpr const char* kNoContactVerdict =
    "no verdict: the oil never reached the boom (raise time.end or start the boom nearer)";

/// The verdict in words, as one clause that starts in lower case and has no full stop. Under the
/// loss-rate rule, e.g. "the boom failed at t = 7.10 s by drainage: the net oil loss rate stayed
/// above 0.002 m²/s for 1 s (first loss); gross loss (0.02 m²/s) at t = 9.30 s; 89.4% of the
/// released oil escaped" or "the boom held the oil: the net loss rate peaked at 0.0011 m²/s,
/// below first loss (0.002 m²/s for 1 s); 1.2% of the released oil escaped"; under the escaped
/// fraction's rule "the boom failed at t = 7.10 s by drainage and critical accumulation; 89.4% of
/// the released oil escaped" or "the boom held the oil: 1.2% of the released oil escaped (it
/// fails beyond 5% after the initial transient)"; or "no verdict: the oil never reached the boom
/// (…)".
std::string verdict_words(const Verdict& v);

/// When the tow is not complete (tow_complete 0): "the tow is not complete: the run ended with
/// the boom at x = 8.89 m, before boom.x_end = 1 m, so the verdict is for a shorter tow" (the
/// last part for a held verdict only). Empty otherwise.
std::string tow_words(const Verdict& v);

/// A clause as a sentence: its first letter in upper case and a full stop at the end.
std::string as_sentence(std::string clause);

/// "drainage", "critical accumulation and splash-over", … from summary.json's mode names.
std::string failure_mode_words(const std::vector<std::string>& modes);

}  // namespace boomsph
