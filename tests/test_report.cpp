// report.html and the paper's index.html: verdicts, every referenced file exists, the plot
// script, and headless Chromium opens both pages without a console message.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "io/case_file.hpp"
#include "core/errors.hpp"
#include "io/output.hpp"
#include "post/png.hpp"
#include "post/process.hpp"
#include "post/render.hpp"
#include "post/report.hpp"
#include "flume/simulation.hpp"

#include "test_util.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;
using namespace boomsph;

namespace {

using tu::TempDir;

using tu::put;
using tu::slurp;

int sh(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string url_decode(const std::string& s) {
  std::string o;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size()) {
      o += static_cast<char>(std::stoi(s.substr(i + 1, 2), nullptr, 16));
      i += 2;
    } else {
      o += s[i];
    }
  }
  return o;
}

// every src= and href= of an HTML page that is not a data: URI or an anchor must be a file
std::vector<std::string> missing_references(const std::string& html_path, int* count = nullptr) {
  const std::string html = slurp(html_path);
  const std::string base = fs::path(html_path).parent_path().string();
  std::vector<std::string> missing;
  int n = 0;
  // (std::regex recurses per character and overflows the stack on a long data: URI)
  for (const std::string a : {"src=\"", "href=\""}) {
    for (std::size_t p = html.find(a); p != std::string::npos; p = html.find(a, p + 1)) {
      const std::size_t b = p + a.size(), e = html.find('"', b);
      if (e == std::string::npos) break;
      if (p > 0 && std::isalnum(static_cast<unsigned char>(html[p - 1]))) continue;
      const std::string ref = html.substr(b, e - b);
      if (ref.empty() || ref[0] == '#' || ref.rfind("data:", 0) == 0) continue;
      EXPECT_EQ(ref.find("://"), std::string::npos) << "an outside reference: " << ref;
      ++n;
      if (!fs::is_regular_file(base + "/" + url_decode(ref))) missing.push_back(ref);
    }
  }
  if (count) *count = n;
  return missing;
}

const char* kTankCase = R"toml(
[case]
name = "tank"
description = "Still water in a small tank (report test)"
[resolution]
dx = 0.1
h_over_dx = 2.0
[[phases]]
name = "water"
rho0 = 1000.0
nu = 1.0e-6
[time]
end = 0.03
output_interval = 0.01
[output]
animation = true
[[fluid]]
phase = "water"
min = [0.0, 0.0]
max = [1.0, 0.6]
[[walls]]
type = "box"
min = [0.0, 0.0]
max = [1.0, 1.0]
layers = 2
)toml";

// A synthetic flume run folder: summary, run.json, case, a time series and one picture.
void fake_flume_run(const std::string& dir, bool failed) {
  const char* case_text = R"toml(
[case]
name = "fake-flume"
[resolution]
dx = 0.05
[[phases]]
name = "water"
rho0 = 1000.0
nu = 1.0e-6
[[phases]]
name = "heavy oil"
rho0 = 995.0
nu = 3.0e-2
[flume]
length = 2.0
depth = 0.4
wall_height = 0.7
[[slick]]
phase = "heavy oil"
min = [0.4, 0.4]
max = [0.8, 0.5]
[boom]
x0 = 1.4
float_width = 0.15
float_height = 0.2
skirt_length = 0.2
)toml";
  put(dir + "/case.toml", case_text);
  put(dir + "/run.json", json{{"overrides", {"boom.speed=0.7", "time.end=12"}}, {"case_name", "fake-flume"}}.dump());
  json s{{"case", "fake-flume"},          {"status", "finished"},       {"particles", 1234},
         {"fluid_particles", 1000},       {"steps", 5000},              {"simulated_time", 12.0},
         {"wall_seconds", 33.3},          {"particle_steps_per_second", 1.5e5},
         {"oil_released", 0.04},          {"oil_escaped_fraction", failed ? 0.081 : 0.012},
         {"failed", failed},              {"failure_mode", failed ? json{"drainage", "critical_accumulation"} : json::array()},
         {"failure_time", failed ? json(12.34) : json(nullptr)}, {"version", "test"}};
  put(dir + "/summary.json", s.dump(2));
  put(dir + "/timeseries.csv",
      "t,p1,step,dt,kinetic_energy,fluid_particles,oil_released,oil_not_released,oil_contained,oil_escaped,"
      "oil_escaped_fraction,oil_mass_error,boom_x,boom_y,boom_vy,boom_fx,boom_fy\n"
      "0,1,0,0,0,1000,0.04,0,0.04,0,0,0,1.4,0.4,0,0,0\n"
      "0.5,2,100,1e-4,0.1,1000,0.04,0,0.039,0.001,0.025,1e-16,1.2,0.41,0.01,-3,5\n"
      "1.0,3,200,1e-4,0.2,1000,0.04,0,0.037,0.003,0.075,1e-16,1.0,0.39,-0.01,-4,6\n");
  // one picture, drawn for real
  std::vector<double> x{0.5, 0.6, 1.4}, y{0.2, 0.45, 0.4}, v{0, 0.1, 0};
  std::vector<std::int16_t> ph{0, 1, -1};
  std::vector<std::uint8_t> k{0, 0, 2};
  PictureInput in;
  in.x = &x, in.y = &y, in.vx = &v, in.vy = &v, in.phase = &ph, in.kind = &k;
  in.phase_names = {"water", "heavy oil"};
  in.dx = 0.05;
  in.time = 12;
  fs::create_directories(dir + "/pictures");
  render_png(in, PictureOptions{}, dir + "/pictures/pic_00120.png");
  put(dir + "/pictures/index.json",
      R"([{"file": "pictures/pic_00120.png", "time": 12.0, "output": 120, "zoom": false},
          {"file": "pictures/gone.png", "time": 13.0, "output": 130, "zoom": false}])");
}

bool chromium_ok(const std::string& page, const std::string& shot, std::string& log) {
  TempDir profile("chromium");
  const std::string logf = profile.path + "/log.txt";
  const std::string cmd = fmt::format(
      "timeout 90 /usr/bin/chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run "
      "--disable-background-networking --disable-component-update --disable-sync --user-data-dir='{}/profile' "
      "--window-size=1280,2000 --screenshot='{}' --enable-logging=stderr --v=0 'file://{}' > '{}' 2>&1",
      profile.path, shot, page, logf);
  const int rc = sh(cmd);
  log = slurp(logf);
  return rc == 0;
}

std::vector<std::string> console_lines(const std::string& log) {
  std::vector<std::string> out;
  std::stringstream ss(log);
  std::string line;
  while (std::getline(ss, line))
    if (line.find(":CONSOLE") != std::string::npos) out.push_back(line);
  return out;
}

std::vector<PaperRunInfo> paper_runs(const std::string& dir) {
  struct R {
    const char *name, *fig, *side, *paper;
    bool paper_failed, failed;
  };
  const R rs[] = {{"fig4-light", "4", "left", "a little oil escapes at first, then the slick is contained", false, false},
                  {"fig4-heavy", "4", "right", "fails repeatedly under the skirt (entrainment + drainage)", true, true},
                  {"fig5-u03", "5", "left", "contained", false, false},
                  {"fig5-u07", "5", "right", "fails (drainage + critical accumulation)", true, true},
                  {"fig6-minus30", "6", "left", "contained", false, false},
                  {"fig6-plus30", "6", "right", "fails (planing)", true, false},
                  {"fig7-calm", "Figure 7", "left", "contained", false, false},
                  {"fig7-waves", "7", "right", "fails periodically (splash-over and under-skirt loss)", true, true}};
  std::vector<PaperRunInfo> v;
  for (const auto& r : rs) {
    PaperRunInfo p;
    p.name = r.name, p.figure = r.fig, p.side = r.side, p.paper_outcome = r.paper;
    p.paper_failed = r.paper_failed;
    p.caption = std::string("caption of ") + r.name;
    p.verdict.kind = r.failed ? VerdictKind::Failed : VerdictKind::Held;
    p.verdict.oil_reached_boom = true;
    p.verdict.escaped_fraction = r.failed ? 0.12 : 0.01;
    if (r.failed) p.verdict.modes = {"drainage"}, p.verdict.failure_time = 9.5;
    p.wall_seconds = 100;
    p.run_dir = std::string("runs/") + r.name;
    fake_flume_run(dir + "/" + p.run_dir, r.failed);
    write_run_report(dir + "/" + p.run_dir);
    v.push_back(p);
  }
  return v;
}

}  // namespace

TEST(Verdict, InWords) {
  const double thr = 0.05;
  const std::string failed = failure_verdict(R"({"failed": true, "failure_time": 12.34, "failure_mode": ["drainage"],
                                "oil_escaped_fraction": 0.081, "oil_released": 1})",
                                             thr);
  EXPECT_EQ(failed.rfind("The boom failed at t = 12.34 s by drainage; 8.1% of the released oil escaped", 0), 0u) << failed;
  const std::string held = failure_verdict(R"({"failed": false, "oil_escaped_fraction": 0.012, "oil_released": 1})", thr);
  EXPECT_EQ(held.rfind("The boom held the oil: 1.2% of the released oil escaped", 0), 0u) << held;
  EXPECT_NE(held.find("5%"), std::string::npos) << held;
  const std::string two = failure_verdict(
      R"({"failed": true, "failure_time": 3, "failure_mode": ["splash_over", "critical_accumulation"],
          "oil_escaped_fraction": 0.3})",
      thr);
  EXPECT_NE(two.find("by splash-over and critical accumulation"), std::string::npos) << two;
  // escaped during the transient mostly: held, and says how much of it in the transient
  const std::string tr = failure_verdict(
      R"({"failed": false, "oil_escaped_fraction": 0.09, "oil_released": 1.0, "oil_escaped_in_transient": 0.08,
          "oil_escaped_after_transient": 0.01, "transient_end": 2.5})",
      thr);
  EXPECT_EQ(tr.rfind("The boom held the oil: 9.0% of the released oil escaped, 8.0% during the initial transient", 0), 0u)
      << tr;
  EXPECT_NE(tr.find("t = 2.50 s"), std::string::npos) << tr;
  // the oil never reached the boom: no verdict, whatever escaped (here: nothing)
  const std::string none = failure_verdict(
      R"({"failed": false, "oil_escaped_fraction": 0.0, "oil_released": 0.5, "transient_end": null})", thr);
  EXPECT_EQ(none.rfind("No verdict: the oil never reached the boom", 0), 0u) << none;
  EXPECT_EQ(failure_verdict(R"({"particles": 10})", thr), "");
  EXPECT_EQ(failure_verdict("not json", thr), "");
  EXPECT_EQ(failure_mode_words({"entrainment", "drainage", "planing"}), "entrainment, drainage and planing");
  EXPECT_EQ(html_escape("<a href=\"x\">&'"), "&lt;a href=&quot;x&quot;&gt;&amp;&#39;");
}

TEST(Report, EveryReferencedFileExists) {
  TempDir td("report");
  fake_flume_run(td.path, true);
  put(td.path + "/animation.png", slurp(td.path + "/pictures/pic_00120.png"));
  write_run_report(td.path, {"a note for the reader"});
  const std::string html = slurp(td.path + "/report.html");
  int refs = 0;
  EXPECT_TRUE(missing_references(td.path + "/report.html", &refs).empty());
  EXPECT_GE(refs, 5);  // picture links, animation, case.toml, run.json, summary.json, timeseries.csv
  EXPECT_NE(html.find("The boom failed at t = 12.34 s by drainage and critical accumulation; 8.1% of the released oil escaped."),
            std::string::npos);
  EXPECT_NE(html.find("boom.speed=0.7"), std::string::npos);         // the overrides
  EXPECT_NE(html.find("data:image/png;base64,"), std::string::npos);  // pictures embedded
  EXPECT_NE(html.find("a note for the reader"), std::string::npos);
  EXPECT_NE(html.find("heavy oil"), std::string::npos);              // the phases
  EXPECT_EQ(html.find("gone.png"), std::string::npos);                // a listed picture that is not there
  EXPECT_EQ(run_verdict(td.path).rfind("The boom failed", 0), 0u);
}

TEST(Report, WorksWithoutSummaryOrCase) {
  TempDir td("bare");
  EXPECT_NO_THROW(write_run_report(td.path));
  EXPECT_TRUE(fs::exists(td.path + "/report.html"));
  EXPECT_TRUE(missing_references(td.path + "/report.html").empty());
  EXPECT_EQ(run_verdict(td.path), "");
  EXPECT_THROW(write_run_report(td.path + "/no/such/folder"), IoError);
}

TEST(PaperIndex, EightRunsAsInThePaper) {
  TempDir td("paper");
  const auto runs = paper_runs(td.path);
  write_paper_index(td.path, runs);
  const std::string html = slurp(td.path + "/index.html");
  int refs = 0;
  EXPECT_TRUE(missing_references(td.path + "/index.html", &refs).empty());
  EXPECT_GE(refs, 16);  // a picture and a report per run
  for (const char* f : {"Figure 4", "Figure 5", "Figure 6", "Figure 7"}) EXPECT_NE(html.find(f), std::string::npos) << f;
  EXPECT_NE(html.find("Oil spill containment with two skirt angles"), std::string::npos);
  for (const auto& r : runs) {
    EXPECT_NE(html.find(r.name), std::string::npos);
    EXPECT_NE(html.find("runs/" + r.name + "/report.html"), std::string::npos);
    EXPECT_NE(html.find(html_escape(r.paper_outcome)), std::string::npos);
  }
  // figure 4 comes before figure 5, left before right
  EXPECT_LT(html.find("id=\"figure-4\""), html.find("id=\"figure-5\""));
  const auto f6 = html.find("id=\"figure-6\"");
  EXPECT_LT(html.find("Left: fig6-minus30", f6), html.find("Right: fig6-plus30", f6));
  EXPECT_NE(html.find("differs from the paper"), std::string::npos);  // fig6-plus30 held here
}

TEST(PlotScript, MakesThePlots) {
  if (::access("/usr/bin/python3", X_OK) != 0 || sh("/usr/bin/python3 -c 'import numpy, matplotlib' 2>/dev/null") != 0)
    GTEST_SKIP() << "/usr/bin/python3 with numpy and matplotlib is not installed";
  TempDir td("plots");
  fake_flume_run(td.path, true);
  const std::string script = std::string(BOOMSPH_SOURCE_DIR) + "/scripts/plot_timeseries.py";
  ASSERT_EQ(sh(fmt::format("/usr/bin/python3 '{}' '{}' --threshold 0.05 > '{}/log' 2>&1", script, td.path, td.path)), 0)
      << slurp(td.path + "/log");
  for (const char* f : {"oil.png", "boom.png", "gauges.png", "run.png"}) EXPECT_TRUE(fs::exists(td.path + "/plots/" + f)) << f;
  const json idx = json::parse(slurp(td.path + "/plots/index.json"));
  EXPECT_EQ(idx.size(), 4u);
  write_run_report(td.path);
  EXPECT_TRUE(missing_references(td.path + "/report.html").empty());
  EXPECT_NE(slurp(td.path + "/report.html").find("Escaped oil fraction"), std::string::npos);
  // a time series with a bad header is refused with exit status 2
  put(td.path + "/bad/timeseries.csv", "x,y\n1,2\n");
  EXPECT_EQ(sh(fmt::format("/usr/bin/python3 '{}' '{}/bad' > /dev/null 2>&1", script, td.path)), 2);
}

// A real run of the binary: pictures by default (first and last), animation, plots, report.
TEST(ReportRun, TinyTankRunWritesACompleteReport) {
  TempDir td("tank");
  put(td.path + "/tank.toml", kTankCase);
  const std::string out = td.path + "/out";
  ASSERT_EQ(sh(fmt::format("PATH=/nonexistent-boomsph '{}' run '{}/tank.toml' --out '{}' --no-progress --threads 1 > '{}/log' 2>&1",
                           BOOMSPH_EXE, td.path, out, td.path)),
            0)
      << slurp(td.path + "/log");
  const auto pics = read_picture_index(out);
  ASSERT_EQ(pics.size(), 2u);  // no picture keys: the first and the last state
  EXPECT_NEAR(pics[0].time, 0.0, 1e-12);
  EXPECT_NEAR(pics[1].time, 0.03, 1e-9);
  EXPECT_TRUE(fs::exists(out + "/animation.png"));
  EXPECT_TRUE(missing_references(out + "/report.html").empty());
  const std::string html = slurp(out + "/report.html");
  EXPECT_NE(html.find("no boom"), std::string::npos);
  EXPECT_NE(html.find("ffmpeg is not on PATH"), std::string::npos);
  // forcing a new run into the folder clears what the last one drew; plots that fail do not
  // fail the run, and the report says so
  ASSERT_EQ(sh(fmt::format("PATH=/nonexistent-boomsph BOOMSPH_PLOT_SCRIPT=/nonexistent-boomsph/plot.py '{}' run "
                           "'{}/tank.toml' --out '{}' --force --no-progress --threads 1 "
                           "--set output.animation=false --set output.picture_every=2 > '{}/log' 2>&1",
                           BOOMSPH_EXE, td.path, out, td.path)),
            0)
      << slurp(td.path + "/log");
  EXPECT_NE(slurp(td.path + "/log").find("warning: could not write the plots"), std::string::npos) << slurp(td.path + "/log");
  EXPECT_NE(slurp(out + "/report.html").find("Plots failed"), std::string::npos);
  EXPECT_FALSE(fs::exists(out + "/plots/oil.png"));
  EXPECT_FALSE(fs::exists(out + "/animation.png"));
  const auto pics2 = read_picture_index(out);
  ASSERT_EQ(pics2.size(), 2u);  // outputs 0 and 2 of 0..3
  EXPECT_EQ(pics2[1].output, 2);
  EXPECT_TRUE(missing_references(out + "/report.html").empty());
}

// A folder that cannot be written: warnings naming the file, never an exception.
TEST(ReportRun, PictureErrorsAreWarningsOnly) {
  TempDir td("unwritable");
  put(td.path + "/file", "not a folder");
  const std::string dir = td.path + "/file/run";
  Case c = parse_case(kTankCase, "tank.toml");
  c.picture_every = 1;
  const Simulation sim(c);
  std::vector<double> done;
  testing::internal::CaptureStderr();
  EXPECT_NO_THROW(render_run_pictures(dir, sim, 0, done));
  EXPECT_NO_THROW(finish_run_pictures(dir, sim, {{0.0, "snapshots/snap_00000.vtu"}}));
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("warning"), std::string::npos) << err;
  EXPECT_NE(err.find(dir), std::string::npos) << err;
}

TEST(ReportRun, Mp4WhenFfmpegIsOnPath) {
  if (find_on_path("ffmpeg").empty()) GTEST_SKIP() << "ffmpeg is not on PATH";
  TempDir td("mp4");
  put(td.path + "/tank.toml", kTankCase);
  const std::string out = td.path + "/out";
  ASSERT_EQ(sh(fmt::format("BOOMSPH_PLOT_SCRIPT=/nonexistent-boomsph/plot.py '{}' run '{}/tank.toml' --out '{}' "
                           "--no-progress --threads 1 > '{}/log' 2>&1",
                           BOOMSPH_EXE, td.path, out, td.path)),
            0)
      << slurp(td.path + "/log");
  ASSERT_TRUE(fs::exists(out + "/animation.mp4")) << slurp(td.path + "/log");
  EXPECT_GT(fs::file_size(out + "/animation.mp4"), 1000u);
  EXPECT_FALSE(fs::exists(out + "/animation.png"));
  EXPECT_FALSE(fs::exists(out + "/animation.tmp.mp4"));
  EXPECT_FALSE(fs::exists(out + "/pictures/frames"));
  const std::string html = slurp(out + "/report.html");
  EXPECT_NE(html.find("<video"), std::string::npos);
  EXPECT_TRUE(missing_references(out + "/report.html").empty());
}

TEST(Chromium, OpensReportAndIndexWithoutConsoleErrors) {
  if (::access("/usr/bin/chromium", X_OK) != 0) GTEST_SKIP() << "/usr/bin/chromium is not installed";
  TempDir td("browser");
  const auto runs = paper_runs(td.path);
  write_paper_index(td.path, runs);
  // a run report with an animated PNG, plots and notes as a finished run has them
  const std::string run = td.path + "/runs/fig4-heavy";
  const std::string pic = run + "/pictures/pic_00120.png";
  ASSERT_EQ(write_apng({pic, pic, pic}, 4, run + "/animation.png"), 3);
  fs::create_directories(run + "/plots");
  fs::copy_file(pic, run + "/plots/oil.png");
  put(run + "/plots/index.json", R"([{"file": "plots/oil.png", "title": "Escaped oil fraction"}])");
  put(run + "/pictures/notes.json", R"(["ffmpeg is not on PATH: the animation is an animated PNG (APNG), not an MP4."])");
  write_run_report(run);
  ASSERT_TRUE(missing_references(run + "/report.html").empty());
  for (const std::string& page : std::vector<std::string>{run + "/report.html", td.path + "/index.html"}) {
    const std::string shot = td.path + "/shot.png";
    std::error_code ec;
    fs::remove(shot, ec);
    std::string log;
    EXPECT_TRUE(chromium_ok(page, shot, log)) << page << "\n" << log;
    EXPECT_TRUE(fs::exists(shot) && fs::file_size(shot) > 1000) << page << "\n" << log;
    const auto lines = console_lines(log);
    EXPECT_TRUE(lines.empty()) << page << ": " << (lines.empty() ? "" : lines.front());
  }
}
