#pragma once
// The paper's eight runs (Yang & Liu 2013, Figures 4-7): what each is, what the paper reports,
// and the figures' captions. `boomsph paper` runs them from cases/paper/ (or cases/consistent/)
// and the paper index (report.hpp) lays them out as the paper's figures.
#include <string>
#include <vector>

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

}  // namespace boomsph
