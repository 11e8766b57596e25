#pragma once
// Parameter sweeps and critical values: the grid of runs, one run's outcome, sweep.csv, the
// failure-envelope picture, and the boom's draft and densimetric Froude number.
#include <limits>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "flume/verdict.hpp"

namespace boomsph {

struct Case;

/// One --vary option: a case key and the values it takes (as text, passed on as --set key=value).
struct VaryKey {
  std::string key;
  std::vector<std::string> values;
};

/// Parse "key=v1,v2,..." or "key=lo:hi:step" (hi included within step/1000). Throws CaseError.
VaryKey parse_vary(const std::string& spec);

/// Every combination of the values, the last key varying fastest.
std::vector<std::vector<std::string>> sweep_grid(const std::vector<VaryKey>& keys);

/// Folder name of a run: "key_value__key_value" with characters outside [A-Za-z0-9._+-] as '-'.
std::string sweep_run_name(const std::vector<std::string>& keys, const std::vector<std::string>& values);

/// A number as the text sweeps and `critical` use for it (shortest of %.6g).
std::string sweep_value_text(double v);

/// What became of one run.
struct RunOutcome {
  std::string name;                 // folder under DIR/runs
  std::vector<std::string> values;  // the varied values
  // "finished", "unstable" (exit 3), "interrupted", "error" (another non-zero exit) or "missing"
  std::string status = "missing";
  int exit_status = -1;
  double wall_seconds = std::numeric_limits<double>::quiet_NaN();
  /// The run's verdict: summary.json's for a finished run; for an unstable one, failed when more
  /// than the threshold had escaped at its last output, else none; none for the rest.
  Verdict verdict;

  bool failed() const { return verdict.failed(); }
  /// For bisection: +1 failed, 0 held, -1 no verdict (the oil never reached the boom, unstable
  /// before the oil escaped, or no result)
  int sign() const;
  /// The verdict in words (verdict_words)
  std::string verdict_words() const;
  /// sweep.csv's and critical.json's "known": a finished run, or an unstable one whose escaped
  /// fraction is known
  bool known() const;
};

/// Read a run folder: summary.json when the run finished, else the last timeseries.csv row.
/// `exit_status` is the run's exit status (-1: unknown); `threshold` the case's failure.threshold,
/// `boom_x_end` its boom.x_end (for the words about the tow).
RunOutcome read_run_outcome(const std::string& dir, int exit_status, double threshold,
                            double boom_x_end = Verdict::kUnknown);

/// One run in critical.json: value, run, status, exit_status, verdict ("failed", "contained" or
/// "undecided", as the bisection reads it), run_verdict (summary.json's "failed", "held" or
/// "no_verdict"), verdict_words, oil_reached_boom, tow_complete, escaped_fraction, failure_time,
/// failure_mode, wall_seconds.
nlohmann::json critical_run_json(const RunOutcome& r, double value);

/// sweep.csv: one row a run.
std::string sweep_csv(const std::vector<VaryKey>& keys, const std::vector<RunOutcome>& runs);

/// The failure envelope as a PNG: for one or two varied keys, one cell a run, coloured by escaped
/// fraction and marked with the failure modes. Throws IoError if it cannot be written, CaseError for
/// more than two keys.
void write_envelope_png(const std::vector<VaryKey>& keys, const std::vector<RunOutcome>& runs, double threshold,
                        const std::string& title, const std::string& path);

/// The boom's draft D: depth of its lowest point (the skirt's tip) below the still waterline at the
/// start. 0 when the case has no boom.
double boom_draft(const Case& c);

/// U / sqrt(g D (1 - rho_oil/rho_water)) with the case's phases "water" and "oil" (or the inlet's
/// phase); NaN when the case lacks them or the oil is not lighter than water.
double densimetric_froude(const Case& c, double speed);

}  // namespace boomsph
