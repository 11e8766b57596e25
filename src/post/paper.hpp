#pragma once
// The paper's eight runs (Yang & Liu 2013, Figures 4-7): what each is, what the paper reports,
// and the figures' captions. `boomsph paper` runs them from cases/paper/ (or cases/consistent/)
// and the paper index (report.hpp) lays them out as the paper's figures.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "post/report.hpp"
#include "post/sweep.hpp"

namespace boomsph {

struct PaperRun {
  const char* name;           // the case file's stem, e.g. "fig4-light"
  const char* figure;         // "4" .. "7"
  const char* side;           // "left" or "right"
  const char* caption;        // this panel in words, e.g. "light oil, skirt 10°, 0.7 m/s, no waves"
  bool paper_failed;          // the paper's verdict
  const char* paper_outcome;  // what the paper reports, in its words
  std::vector<std::string> paper_modes;
};

/// The eight, in the paper's order.
const std::vector<PaperRun>& paper_runs();

/// The run called `name`, or nullptr.
const PaperRun* find_paper_run(const std::string& name);

/// The paper's caption of figure "4" .. "7", or "" for another.
std::string paper_figure_caption(const std::string& figure);

/// One run of `boomsph paper`: its entry in paper.json, its row in paper.md's table and its
/// panel in index.html, all from the run's verdict.
struct PaperRow {
  nlohmann::json json;
  std::string markdown;  // "| 4 left | fig4-light | … |\n"
  PaperRunInfo info;
};

/// The header of paper.md's table (two lines).
std::string paper_table_header();

/// The row of run `r`, which ended as `o` (read_run_outcome of its folder, DIR/NAME).
PaperRow paper_row(const PaperRun& r, const RunOutcome& o);

}  // namespace boomsph
