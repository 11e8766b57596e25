#pragma once
// report.html for one run, and index.html for the paper's eight runs. Both are plain HTML
// with inline CSS, no script and nothing fetched from outside the folder they are in.
#include <optional>
#include <string>
#include <vector>

#include "flume/verdict.hpp"

namespace boomsph {

/// One of the paper's runs, for write_paper_index.
struct PaperRunInfo {
  std::string name;           // e.g. "fig4-light"
  std::string figure;         // "4" .. "7" (a leading "Figure " is accepted)
  std::string side;           // "left" or "right"
  std::string caption;        // this panel's caption, e.g. "light oil, skirt 10°, 0.7 m/s"
  std::string paper_outcome;  // what the paper reports
  bool paper_failed = false;  // the paper's verdict
  std::string run_dir;        // relative to dir
  Verdict verdict;            // ours (no verdict for a run that did not finish)
  double wall_seconds = 0;
};

/// Write DIR/report.html for the run in DIR from the files the run left there: case.toml and
/// run.json (parameters and overrides), summary.json, pictures/index.json, plots/index.json,
/// animation.mp4 or animation.png, pictures/notes.json. Pictures and plots are embedded (base64,
/// up to a size budget) and linked; every file it links exists. `notes` are shown as well.
/// Throws IoError if the report cannot be written.
void write_run_report(const std::string& dir, const std::vector<std::string>& notes = {});

/// The verdict as sentences (verdict_words, and tow_words when the tow is not complete), e.g.
/// "The boom failed at t = 12.34 s by drainage; 8.1% of the released oil escaped." The run's
/// report, the paper's index and paper.md say it in these words.
std::string verdict_sentences(const Verdict& v);

/// The verdict in words from a run's summary.json (verdict_sentences of read_verdict).
/// `threshold` is the case's failure.threshold. Empty for a run without a boom (no oil
/// accounting in the summary).
std::string failure_verdict(const std::string& summary_json_text, double threshold);

/// The verdict of the run in DIR, from summary.json and the case (its threshold and boom.x_end);
/// nullopt if the run has no boom or no summary.
std::optional<Verdict> read_run_verdict(const std::string& dir);

/// The verdict for the run in DIR in words (verdict_sentences); empty if the run has no boom or
/// no summary.
std::string run_verdict(const std::string& dir);

/// Write DIR/index.html: the runs arranged as in the paper's Figures 4-7 (left and right),
/// each with the paper's caption and outcome beside ours, one picture of the run and a link
/// to its report.html. Runs whose figure is not 4-7 are listed after them. `model`, when not
/// empty, names the model the runs used (e.g. "the consistent model (docs/model.md §6.2)").
/// Throws IoError if the page cannot be written.
void write_paper_index(const std::string& dir, const std::vector<PaperRunInfo>& runs, const std::string& model = "");

/// Escape &, <, >, " and ' for HTML text and attribute values.
std::string html_escape(const std::string& s);

}  // namespace boomsph
