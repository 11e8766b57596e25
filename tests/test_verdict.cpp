// A run's verdict is said the same way by every output: for a run whose oil never reached the
// boom, one held, one failed and one whose tow is not complete, report.html's banner, sweep.csv's
// row, critical.json's entry, paper.json's entry, paper.md's row and index.html's row are parsed
// and must agree with each other and with the run's summary.json.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "flume/verdict.hpp"
#include "io/summary.hpp"
#include "post/paper.hpp"
#include "post/report.hpp"
#include "post/sweep.hpp"

#include "test_util.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;
using namespace boomsph;

namespace {

using tu::TempDir;

// A towed boom (x0 = 2 m toward boom.x_end = 0.5 m) and a slick; failure.threshold 4%.
const std::string kCase = R"toml(
[case]
name = "verdict"
[resolution]
dx = 0.05
)toml" + tu::kWaterAndLightOil + R"toml(
[time]
end = 6.0
[flume]
length = 3.0
depth = 0.6
wall_height = 1.0
[[slick]]
phase = "oil"
min = [0.5, 0.6]
max = [1.5, 0.7]
[boom]
x0 = 2.0
speed = 0.5
x_end = 0.5
float_width = 0.3
float_height = 0.2
skirt_length = 0.2
[failure]
threshold = 0.04
)toml";

enum class Scenario { NoContact, Held, Failed, HeldShortTow, NoContactShortTow };

const char* scenario_name(Scenario s) {
  switch (s) {
    case Scenario::NoContact: return "no-contact";
    case Scenario::Held: return "held";
    case Scenario::Failed: return "failed";
    case Scenario::HeldShortTow: return "held-short-tow";
    case Scenario::NoContactShortTow: return "no-contact-short-tow";
  }
  return "?";
}

// The summary.json a run of kCase leaves in each case (the keys that boomsph run writes).
json fake_summary(Scenario sc) {
  const bool failed = sc == Scenario::Failed;
  const bool contact = sc == Scenario::Held || sc == Scenario::Failed || sc == Scenario::HeldShortTow;
  const bool tow = sc != Scenario::HeldShortTow && sc != Scenario::NoContactShortTow;
  const double released = 0.1;
  // the held run lost more than the threshold in all, most of it in the forgiven transient
  const double ef = failed ? 0.231 : sc == Scenario::Held ? 0.062 : contact ? 0.012 : 0.0;
  const double early = sc == Scenario::Held ? 0.05 * released : 0.0;
  return json{{"case", "verdict"},
              {"status", "finished"},
              {"version", "test"},
              {"simulated_time", tow ? 3.4 : 1.5},
              {"wall_seconds", 12.5},
              {"oil_released", released},
              {"oil_contained", released * (1 - ef)},
              {"oil_escaped", released * ef},
              {"oil_escaped_fraction", ef},
              {"oil_escaped_in_transient", early},
              {"oil_escaped_after_transient", released * ef - early},
              {"oil_mass_error", 1e-16},
              {"verdict", failed ? "failed" : contact ? "held" : "no_verdict"},
              {"failed", failed},
              {"failure_mode", failed ? json{"drainage", "critical_accumulation"} : json::array()},
              {"failure_time", failed ? json(2.875) : json(nullptr)},
              {"boom_submerged", false},
              {"boom_lost", false},
              {"submergence_time", nullptr},
              {"transient_end", contact ? json(2.5) : json(nullptr)},
              {"boom_x", tow ? 0.49 : 1.55},
              {"tow_complete", tow}};
}

void fake_run(const std::string& dir, const json& summary) {
  tu::put(dir + "/case.toml", kCase);
  tu::put(dir + "/run.json", json{{"overrides", json::array()}, {"case_name", "verdict"}}.dump());
  tu::put(dir + "/summary.json", summary.dump(2));
}

using tu::attribute;
using tu::element_text;
using tu::html_unescape;

// What one output says, parsed.
struct Said {
  std::string where;
  std::string kind;   // "failed", "held", "no_verdict"
  std::string words;  // the verdict in words, as a sentence
  double failure_time = std::nan("");
  std::vector<std::string> modes;
  double escaped = std::nan("");
  std::string tow;      // "true", "false" or "" (unknown)
  std::string contact;  // oil_reached_boom: "true", "false" or "" (not said)
};

Said from_banner(const std::string& dir) {
  Said s;
  s.where = "report.html";
  const std::string html = tu::slurp(dir + "/report.html");
  const auto at = html.find("<section class=\"verdict");
  EXPECT_NE(at, std::string::npos);
  if (at == std::string::npos) return s;
  const auto end = html.find("</section>", at);
  s.kind = attribute(html, at, "data-verdict");
  // the banner's colour goes with the verdict: red failed, green held, grey for no verdict
  const std::string cls = attribute(html, at, "class");
  const std::string want = s.kind == "failed" ? "verdict failed" : s.kind == "held" ? "verdict held" : "verdict none";
  EXPECT_EQ(cls, want) << dir;
  s.words = element_text(html, at, "<p class=\"verdict-line\"", "p", end);
  const std::string tow_line = element_text(html, at, "<p class=\"tow\"", "p", end);
  s.tow = attribute(html, at, "data-tow-complete");
  if (s.tow == "(none)") s.tow.clear();
  // a second line exactly when the tow is not complete
  EXPECT_EQ(tow_line != "(none)", s.tow == "false") << dir << ": " << tow_line;
  if (tow_line != "(none)") s.words += " " + tow_line;
  // the failure time and the escaped fraction as the banner gives them
  if (const auto p = s.words.find(" at t = "); p != std::string::npos && s.kind == "failed")
    s.failure_time = std::stod(s.words.substr(p + 8));
  if (const auto p = s.words.find("% of the released oil escaped"); p != std::string::npos) {
    const auto b = s.words.find_last_of(' ', p) + 1;
    s.escaped = std::stod(s.words.substr(b, p - b)) / 100;
  }
  return s;
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string f;
  while (std::getline(ss, f, sep)) out.push_back(f);
  return out;
}

Said from_sweep_csv(const std::string& csv) {
  Said s;
  s.where = "sweep.csv";
  const auto lines = split(csv, '\n');
  EXPECT_EQ(lines.size(), 2u) << csv;
  if (lines.size() < 2) return s;
  const auto head = tu::csv_fields(lines[0]), row = tu::csv_fields(lines[1]);
  EXPECT_EQ(head.size(), row.size()) << csv;
  auto col = [&](const std::string& name) {
    for (std::size_t i = 0; i < head.size() && i < row.size(); ++i)
      if (head[i] == name) return row[i];
    ADD_FAILURE() << "no column " << name;
    return std::string();
  };
  s.kind = col("verdict");
  s.words = as_sentence(col("verdict_words"));
  // the older columns say the same
  EXPECT_EQ(col("failed"), s.kind == "failed" ? "true" : "false");
  if (!col("failure_time").empty()) s.failure_time = std::stod(col("failure_time"));
  if (!col("failure_modes").empty()) s.modes = split(col("failure_modes"), ';');
  s.escaped = std::stod(col("escaped_fraction"));
  s.tow = col("tow_complete");
  s.contact = col("oil_reached_boom");
  return s;
}

Said from_json(const std::string& where, const json& j, const char* kind_key, const char* escaped_key) {
  Said s;
  s.where = where;
  s.kind = j.at(kind_key).get<std::string>();
  s.words = as_sentence(j.at("verdict_words").get<std::string>());
  // the older keys say the same: paper.json's failed, critical.json's verdict (the bisection's)
  if (j.contains("failed")) {
    EXPECT_EQ(j["failed"].get<bool>(), s.kind == "failed") << where;
  }
  if (j.contains("run_verdict")) {
    EXPECT_EQ(j.at("verdict"), s.kind == "failed" ? "failed" : s.kind == "held" ? "contained" : "undecided") << where;
  }
  if (j.at("failure_time").is_number()) s.failure_time = j["failure_time"].get<double>();
  s.modes = j.at("failure_mode").get<std::vector<std::string>>();
  s.escaped = j.at(escaped_key).get<double>();
  s.tow = j.at("tow_complete").is_null() ? "" : j["tow_complete"].get<bool>() ? "true" : "false";
  s.contact = j.at("oil_reached_boom").get<bool>() ? "true" : "false";
  return s;
}

// index.html's row of the run: its data-verdict and its "Ours" cell
Said from_index(const std::string& dir, const std::string& run) {
  Said s;
  s.where = "index.html";
  const std::string html = tu::slurp(dir + "/index.html");
  const auto at = html.find("<tr data-run=\"" + run + "\"");
  EXPECT_NE(at, std::string::npos);
  if (at == std::string::npos) return s;
  s.kind = attribute(html, at, "data-verdict");
  std::size_t q = at;
  for (int i = 0; i < 4; ++i) q = html.find("<td>", q + 1);  // Figure, Run, Paper, Ours
  s.words = html_unescape(html.substr(q + 4, html.find("</td>", q) - q - 4));
  return s;
}

struct Outputs {
  json summary;
  std::vector<Said> said;
  std::vector<std::string> md_cells;
  std::string dir;
};

// Everything that says the verdict of the run in DIR/fig4-light, made and parsed.
Outputs outputs_of(const std::string& root, const json& summary) {
  Outputs o;
  o.summary = summary;
  o.dir = root + "/fig4-light";
  fake_run(o.dir, summary);
  write_run_report(o.dir);
  o.said.push_back(from_banner(o.dir));
  const RunOutcome r = read_run_outcome(o.dir, 0, 0.04, 0.5);
  o.said.push_back(from_sweep_csv(sweep_csv({{"boom.speed", {"0.5"}}}, {[&] {
                                               RunOutcome x = r;
                                               x.values = {"0.5"};
                                               return x;
                                             }()})));
  o.said.push_back(from_json("critical.json", critical_run_json(r, 0.5), "run_verdict", "escaped_fraction"));
  const PaperRow row = paper_row(*find_paper_run("fig4-light"), r);
  o.said.push_back(from_json("paper.json", row.json, "verdict", "oil_escaped_fraction"));
  o.md_cells = tu::md_cells(row.markdown);
  write_paper_index(root, {row.info});
  o.said.push_back(from_index(root, "fig4-light"));
  return o;
}

// Every output says what summary.json says, and the same words as the others.
void expect_one_verdict(const Outputs& o, const std::string& kind, const std::string& tow) {
  const json& s = o.summary;
  ASSERT_EQ(s["verdict"], kind);
  const std::string banner_words = o.said.front().words;
  ASSERT_FALSE(banner_words.empty());
  for (const Said& x : o.said) {
    SCOPED_TRACE(x.where);
    EXPECT_EQ(x.kind, kind);
    if (x.where == "report.html" || x.where == "index.html") {
      EXPECT_EQ(x.words, banner_words);  // the verdict and, for a short tow, the tow
    } else if (tow == "false") {
      // the verdict's words alone; the tow has its own column or key
      EXPECT_EQ(banner_words.rfind(x.words + " ", 0), 0u) << x.words << "\n" << banner_words;
    } else {
      EXPECT_EQ(x.words, banner_words);
    }
    if (!x.contact.empty()) {
      EXPECT_EQ(x.contact, s["transient_end"].is_null() ? "false" : "true");
    }
    if (x.where == "index.html") continue;
    if (kind == "failed") {
      EXPECT_NEAR(x.failure_time, s["failure_time"].get<double>(), 0.006);
    } else {
      EXPECT_TRUE(std::isnan(x.failure_time)) << x.failure_time;
    }
    if (x.where != "report.html") {
      EXPECT_EQ(x.modes, s["failure_mode"].get<std::vector<std::string>>());
      EXPECT_NEAR(x.escaped, s["oil_escaped_fraction"].get<double>(), 1e-6);
    } else {
      EXPECT_NEAR(x.escaped, s["oil_escaped_fraction"].get<double>(), 0.0005);
    }
    EXPECT_EQ(x.tow, tow);
  }
  // paper.md: the words in the boomsph column, the failure time in its own, agreement only with a verdict
  ASSERT_EQ(o.md_cells.size(), 10u);
  EXPECT_EQ(o.md_cells[3], banner_words);
  EXPECT_EQ(o.md_cells[9], s.value("failure_rule", std::string("escaped_fraction")));  // the rule it is by
  if (kind == "failed") {
    EXPECT_NEAR(std::stod(o.md_cells[4]), s["failure_time"].get<double>(), 0.006);
  } else {
    EXPECT_EQ(o.md_cells[4], "—");
  }
  // fig4-light: the paper holds the oil
  EXPECT_EQ(o.md_cells[7], kind == "no_verdict" ? "no verdict" : kind == "held" ? "yes" : "**no**");
  // and the report's sentence is the one the report's own reader gives
  EXPECT_EQ(run_verdict(o.dir), banner_words);
}

}  // namespace

TEST(OneVerdict, OilNeverReachedTheBoom) {
  TempDir t("verdict-none");
  const Outputs o = outputs_of(t.path, fake_summary(Scenario::NoContact));
  expect_one_verdict(o, "no_verdict", "true");
  // not "held": the boom never met the oil
  EXPECT_EQ(o.said.front().words.find("held"), std::string::npos) << o.said.front().words;
}

TEST(OneVerdict, Held) {
  TempDir t("verdict-held");
  const Outputs o = outputs_of(t.path, fake_summary(Scenario::Held));
  expect_one_verdict(o, "held", "true");
}

TEST(OneVerdict, Failed) {
  TempDir t("verdict-failed");
  const Outputs o = outputs_of(t.path, fake_summary(Scenario::Failed));
  expect_one_verdict(o, "failed", "true");
}

TEST(OneVerdict, TowNotComplete) {
  TempDir t("verdict-tow");
  const Outputs held = outputs_of(t.path + "/held", fake_summary(Scenario::HeldShortTow));
  expect_one_verdict(held, "held", "false");
  const Outputs none = outputs_of(t.path + "/none", fake_summary(Scenario::NoContactShortTow));
  expect_one_verdict(none, "no_verdict", "false");
  // the tow's line names where the boom stopped and boom.x_end
  const std::string w = held.said.front().words;
  EXPECT_NE(w.find("x = 1.55 m"), std::string::npos) << w;
  EXPECT_NE(w.find("boom.x_end = 0.5 m"), std::string::npos) << w;
}

// A summary.json written before the verdict key: the same verdict from failed and transient_end.
TEST(OneVerdict, SummaryWithoutTheVerdictKey) {
  for (Scenario sc : {Scenario::NoContact, Scenario::Held, Scenario::Failed, Scenario::HeldShortTow}) {
    SCOPED_TRACE(scenario_name(sc));
    TempDir t("verdict-old");
    json s = fake_summary(sc);
    const std::string kind = s["verdict"].get<std::string>();
    const auto with = read_verdict(s, 0.04, 0.5);
    s.erase("verdict");
    const auto without = read_verdict(s, 0.04, 0.5);
    ASSERT_TRUE(with && without);
    EXPECT_EQ(verdict_key(without->kind), kind);
    EXPECT_EQ(verdict_words(*without), verdict_words(*with));
    EXPECT_EQ(tow_words(*without), tow_words(*with));
  }
}

// A run that has not finished has no verdict in any output, even one that had failed by then.
TEST(OneVerdict, UnfinishedRunHasNone) {
  TempDir t("verdict-stopped");
  json s = fake_summary(Scenario::Failed);
  s["status"] = "interrupted";
  s["verdict"] = "no_verdict";  // as boomsph run writes it on a signal
  fake_run(t.path + "/r", s);
  write_run_report(t.path + "/r");
  const Said banner = from_banner(t.path + "/r");
  EXPECT_EQ(banner.kind, "no_verdict");
  const RunOutcome r = read_run_outcome(t.path + "/r", 143, 0.04);
  EXPECT_EQ(r.status, "interrupted");
  EXPECT_EQ(r.verdict.kind, VerdictKind::NoVerdict);
  EXPECT_EQ(as_sentence(r.verdict_words()), banner.words);
  EXPECT_EQ(critical_run_json(r, 0.5)["verdict"], "undecided");
  EXPECT_EQ(critical_run_json(r, 0.5)["run_verdict"], "no_verdict");
}

// The three kinds and the reasons for no verdict each have their own words.
TEST(OneVerdict, EachVerdictItsOwnWords) {
  std::vector<Verdict> vs(6);
  vs[0].kind = VerdictKind::Failed;
  vs[1].kind = VerdictKind::Held;
  vs[2].reason = NoVerdictReason::NoContact;
  vs[3].reason = NoVerdictReason::UnstableEarly;
  vs[4].mark_unfinished("interrupted");
  vs[5].mark_unfinished("missing");
  for (auto& v : vs) v.escaped_fraction = 0.01;
  for (std::size_t i = 0; i < vs.size(); ++i)
    for (std::size_t k = i + 1; k < vs.size(); ++k) EXPECT_NE(verdict_words(vs[i]), verdict_words(vs[k])) << i << " " << k;
  for (VerdictKind k : {VerdictKind::Failed, VerdictKind::Held, VerdictKind::NoVerdict}) {
    VerdictKind back = VerdictKind::Failed;
    ASSERT_TRUE(verdict_kind_of_key(verdict_key(k), back));
    EXPECT_EQ(back, k);
  }
  VerdictKind dummy;
  EXPECT_FALSE(verdict_kind_of_key("contained", dummy));
  EXPECT_EQ(as_sentence("the boom held"), "The boom held.");
}
