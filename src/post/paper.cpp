#include "post/paper.hpp"

namespace boomsph {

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

}  // namespace boomsph
