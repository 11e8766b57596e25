#include "post/paper.hpp"

#include <fmt/format.h>

#include <cmath>

namespace boomsph {

using json = nlohmann::json;

const std::vector<PaperRun>& paper_runs() {
  static const std::vector<PaperRun> runs = {
      {"fig4-light", "4", "left", "light oil, skirt 10°, 0.7 m/s, no waves", false,
       "a little oil escapes at first, then the slick is contained", {}},
      {"fig4-heavy", "4", "right", "heavy oil, skirt 10°, 0.7 m/s, no waves", true,
       "fails repeatedly under the skirt (entrainment + drainage)", {"entrainment", "drainage"}},
      {"fig5-u03", "5", "left", "heavy oil, skirt 0°, 0.3 m/s, no waves", false, "contained", {}},
      {"fig5-u07", "5", "right", "heavy oil, skirt 0°, 0.7 m/s, no waves", true,
       "fails (drainage + critical accumulation)", {"drainage", "critical_accumulation"}},
      {"fig6-minus30", "6", "left", "light oil, skirt −30°, 0.7 m/s, no waves", false, "contained", {}},
      {"fig6-plus30", "6", "right", "light oil, skirt +30°, 0.7 m/s, no waves", true, "fails (planing)", {"planing"}},
      {"fig7-calm", "7", "left", "heavy oil, skirt 0°, 0.5 m/s, no waves", false, "contained", {}},
      {"fig7-waves", "7", "right", "heavy oil, skirt 0°, 0.5 m/s, waves θ = 6° sin(πt)", true,
       "fails periodically (splash-over and under-skirt loss)", {"splash_over", "drainage"}},
  };
  return runs;
}

const PaperRun* find_paper_run(const std::string& name) {
  for (const auto& r : paper_runs())
    if (name == r.name) return &r;
  return nullptr;
}

std::string paper_figure_caption(const std::string& figure) {
  if (figure == "4")
    return "Oil spill containment for light oil (left) and heavy oil (right), skirt angle 10°, boom velocity 0.7 m/s.";
  if (figure == "5")
    return "Oil spill containment with two boom velocities, 0.3 m/s (left) and 0.7 m/s (right), heavy oil, skirt "
           "angle 0°.";
  if (figure == "6")
    return "Oil spill containment with two skirt angles, −30° (left) and 30° (right), light oil, boom velocity 0.7 m/s.";
  if (figure == "7")
    return "Oil spill containment without (left) and with (right) wave effects, heavy oil, skirt angle 0°, boom "
           "velocity 0.5 m/s.";
  return "";
}

std::string paper_table_header() {
  return "| figure | run | paper | boomsph | failed at t (s) | escaped fraction | failure modes | agrees | wall time (s) | rule |\n"
         "|---|---|---|---|---|---|---|---|---|---|\n";
}

PaperRow paper_row(const PaperRun& r, const RunOutcome& o) {
  PaperRow row;
  const Verdict& v = o.verdict;
  json& j = row.json;
  j["name"] = r.name;
  j["figure"] = std::string("Figure ") + r.figure + " " + r.side;
  j["caption"] = r.caption;
  j["paper_outcome"] = r.paper_outcome;
  j["paper_failed"] = r.paper_failed;
  j["exit_status"] = o.exit_status;
  // "failed", "held" or "no_verdict" (also for a run that did not finish), as in its summary.json
  j["verdict"] = verdict_key(v.kind);
  j["verdict_words"] = verdict_words(v);
  j["failure_rule"] = v.rule;
  PaperRunInfo& info = row.info;
  info.name = r.name;
  info.figure = r.figure;
  info.side = r.side;
  info.caption = r.caption;
  info.paper_outcome = r.paper_outcome;
  info.paper_failed = r.paper_failed;
  info.run_dir = r.name;
  info.verdict = v;
  auto finite_or = [](double x, double d) { return std::isfinite(x) ? x : d; };
  if (o.status == "finished") {
    const bool decided = v.kind != VerdictKind::NoVerdict;
    j["failed"] = v.failed();
    j["oil_reached_boom"] = v.oil_reached_boom;
    j["failure_mode"] = v.modes;
    j["oil_escaped_fraction"] = finite_or(v.escaped_fraction, 0.0);
    j["failure_time"] = v.failed() && std::isfinite(v.failure_time) ? json(v.failure_time) : json(nullptr);
    j["tow_complete"] = v.tow_complete < 0 ? json(nullptr) : json(v.tow_complete == 1);
    j["wall_seconds"] = finite_or(o.wall_seconds, 0.0);
    j["agrees"] = decided ? json(v.failed() == r.paper_failed) : json(nullptr);
    info.wall_seconds = finite_or(o.wall_seconds, 0.0);
    const std::string when = v.failed() && std::isfinite(v.failure_time) ? fmt::format("{:.2f}", v.failure_time) : "—";
    const std::string modes = failure_mode_words(v.modes);
    row.markdown = fmt::format("| {} {} | {} | {} | {} | {} | {:.3f} | {} | {} | {:.0f} | {} |\n", r.figure, r.side, r.name,
                               r.paper_outcome, verdict_sentences(v), when, finite_or(v.escaped_fraction, 0.0),
                               modes.empty() ? "—" : modes, !decided ? "no verdict" : v.failed() == r.paper_failed ? "yes" : "**no**",
                               info.wall_seconds, v.rule);
  } else {
    const bool known = o.status != "missing";
    if (known) j["status"] = o.status;
    row.markdown = fmt::format("| {} {} | {} | {} | {} | | | | n/a | | {} |\n", r.figure, r.side, r.name, r.paper_outcome,
                               as_sentence(fmt::format("{} ({}exit {}; see {}.log)", verdict_words(v),
                                                       known ? "status " + o.status + ", " : std::string(),
                                                       o.exit_status, r.name)),
                               v.rule);
  }
  return row;
}

}  // namespace boomsph
