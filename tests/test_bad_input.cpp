// Bad input (docs/errors.md): every malformed case in
// tests/bad_cases/ must make `boomsph check FILE` and `boomsph run FILE --out DIR` exit with
// status 2 at once (the bound below is a guard against a hang or a particle set built before the
// check, not a speed measurement: it holds under the sanitizers on a loaded machine, where a
// check takes 1-3 s), with a message on stderr that names the file and a line ("file:N")
// or the offending key, and `run` must leave DIR uncreated or empty. Never a crash or a hang.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "test_util.hpp"

namespace fs = std::filesystem;

namespace {

const fs::path kCorpus = fs::path(BOOMSPH_SOURCE_DIR) / "tests" / "bad_cases";
constexpr double kMaxSeconds = 10.0;

// What the message must name where the generic "file:N" is not enough (or not there: errors found
// when the particles are built, or a section that is missing altogether).
const std::map<std::string, std::string> kExpected = {
    {"absorber_bad_profile", "absorber.profile"},
    {"absorber_ramp_power_zero", "absorber.ramp_power"},
    {"absorber_scale_negative", "absorber.scale"},
    {"absorber_x1_below_x0", "absorber.x1"},
    {"array_where_table", "'physics'"},
    {"bad_kernel_name", "kernel.type"},
    {"bad_interface_term", "physics.interface_term"},
    {"bad_interface_viscosity", "physics.interface_viscosity"},
    {"boom_outside_flume", "boom.x0"},
    {"boom_meets_pouring_inlet", "boom.x0"},
    {"boom_shape_two_points", "boom.shape[0].polygon"},
    {"boom_skirt_below_floor", "boom.skirt_length"},
    {"boom_without_flume", "'boom'"},
    {"boom_zero_mass", "boom.mass"},
    {"boom_mass_and_buoyancy_ratio", "boom.mass"},
    {"boom_buoyancy_ratio_one", "boom.buoyancy_ratio"},
    {"boom_mass_below_skirt", "boom.mass"},
    {"boom_bad_mass_rule", "boom.mass_rule"},
    {"failure_contact_distance_zero", "failure.contact_distance"},
    {"measure_cell_zero", "measure.cell"},
    {"failure_bad_rule", "failure.rule"},
    {"failure_gross_below_first", "failure.gross_loss_rate"},
    {"box_max_below_min", "fluid[0].max"},
    {"cfl_out_of_range", "time.cfl"},
    {"bad_time_scheme", "time.scheme"},
    {"refine_ratio_four", "refine[0].ratio"},
    {"refine_near_wall", "within 2h"},
    {"refine_mixed_precision", "refine[0]"},
    {"refine_two_diffusions", "refine[1].diffusion"},
    {"lambda_with_verlet", "time.scheme"},
    {"comments_only", "[resolution]"},
    {"coordinate_too_large", "fluid[0].min"},
    {"date_where_number", "time.end"},
    {"deeply_nested", "nested"},
    {"domain_max_below_min", "domain.max"},
    {"dt_min_above_dt_max", "time.dt_min"},
    {"duplicate_key", "'dx'"},
    {"duplicate_section", "'time'"},
    {"empty", "empty"},
    {"fluid_inside_walls", "resolution.dx"},
    {"fluid_missing_max", "fluid[0].max"},
    {"fluid_outside_domain", "domain.max"},
    {"fluid_smaller_than_dx", "resolution.dx"},
    {"flume_wall_below_depth", "flume.wall_height"},
    {"flume_without_carrier", "carrier"},
    {"gauge_bad_type", "gauges[0].type"},
    {"phase_two_carriers", "phases[1].role"},
    {"phase_bad_role", "phases[0].role"},
    {"gauge_duplicate_name", "gauges[1].name"},
    {"gauge_far_away", "gauges[0].point"},
    {"gauge_name_with_comma", "gauges[0].name"},
    {"gauge_phase_undefined", "gauges[0].phase"},
    {"gravity_three_components", "physics.gravity"},
    {"h_over_dx_out_of_range", "resolution.h_over_dx"},
    {"jitter_out_of_range", "resolution.jitter"},
    {"domain_top_bad", "domain.top"},
    {"lambda_cap_without_lambda", "physics.free_surface_lambda_cap"},
    {"huge_float_layers", "walls[0].layers"},
    {"huge_gravity", "physics.gravity"},
    {"inf_end", "time.end"},
    {"inlet_outside_flume", "inlet.x"},
    {"missing_dx", "resolution.dx"},
    {"missing_phases", "[[phases]]"},
    {"missing_resolution", "[resolution]"},
    {"missing_rho0", "phases[0].rho0"},
    {"missing_time", "[time]"},
    {"nan_dx", "resolution.dx"},
    {"negative_dx", "resolution.dx"},
    {"negative_end", "time.end"},
    {"negative_layers", "walls[0].layers"},
    {"negative_max_steps", "time.max_steps"},
    {"negative_rho0", "phases[0].rho0"},
    {"no_fluid", "[[fluid]]"},
    {"not_utf8", "utf-8"},
    {"periodic_without_domain", "domain"},
    {"phase_duplicate", "phases[1].name"},
    {"phase_empty_name", "phases[0].name"},
    {"phase_undefined", "fluid[0].phase"},
    {"point_three_coords", "fluid[0].polygon"},
    {"polygon_too_detailed", "resolution.dx"},
    {"polygon_two_points", "fluid[0].polygon"},
    {"skirt_angle_out_of_range", "boom.skirt_angle"},
    {"string_where_number", "phases[0].rho0"},
    {"table_where_array", "'phases'"},
    {"too_many_boom_particles", "[boom]"},
    {"too_many_outputs", "time.output_interval"},
    {"too_many_particles", "resolution.dx"},
    {"too_many_wall_particles", "[[walls]]"},
    {"unknown_key", "resolution.dxx"},
    {"unknown_key_in_fluid", "fluid[0].velocty"},
    {"unknown_section", "[solver]"},
    {"unknown_wall_type", "walls[0].type"},
    {"wall_side_bad", "walls[0].side"},
    {"wavemaker_huge_height", "wavemaker.height"},
    {"wavemaker_without_flume", "wavemaker"},
    {"wrong_type_dx", "resolution.dx"},
    {"wrong_type_layers", "walls[0].layers"},
    {"zero_dx", "resolution.dx"},
    {"zoom_bad", "output.zoom"},
};

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

struct Result {
  int status = -1;       // exit status, or -1 if the process did not exit normally
  int signal = 0;        // the signal that ended it, if any
  double seconds = 0;
  std::string err;       // standard error
};

/// Run `boomsph ARGS` with a time limit, standard error captured in a temporary file.
Result boomsph(const std::string& args) {
  static int counter = 0;
  const fs::path err = fs::temp_directory_path() /
                       ("boomsph_bad_input_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) + ".err");
  // `timeout` turns a hang into exit status 124 instead of a stuck test
  const std::string cmd = "timeout -s KILL 20 " + quote(BOOMSPH_EXE) + " " + args + " >/dev/null 2>" + quote(err.string());
  const auto t0 = std::chrono::steady_clock::now();
  const int w = std::system(cmd.c_str());
  Result r;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (w != -1 && WIFEXITED(w)) r.status = WEXITSTATUS(w);
  if (w != -1 && WIFSIGNALED(w)) r.signal = WTERMSIG(w);
  std::ifstream in(err, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  r.err = ss.str();
  in.close();
  fs::remove(err);
  return r;
}

std::vector<std::string> corpus() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(kCorpus, ec))
    if (e.is_regular_file() && e.path().extension() == ".toml") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

/// A fresh, empty scratch folder for one test.
fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("boomsph_bad_input_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

/// The message names the file and a line (file:N) or the key of the table.
void expect_message(const std::string& name, const std::string& file, const std::string& err) {
  EXPECT_NE(err.find("boomsph: error: "), std::string::npos) << err;
  EXPECT_NE(err.find(file), std::string::npos) << "the message does not name " << file << ":\n" << err;
  bool line = false;  // "file:N" somewhere
  for (auto at = err.find(file + ":"); at != std::string::npos && !line; at = err.find(file + ":", at + 1)) {
    const std::size_t d = at + file.size() + 1;
    line = d < err.size() && err[d] >= '0' && err[d] <= '9';
  }
  const auto it = kExpected.find(name);
  if (it != kExpected.end())
    EXPECT_NE(err.find(it->second), std::string::npos) << "the message does not name '" << it->second << "':\n" << err;
  else
    EXPECT_TRUE(line) << "the message names no line (" << file << ":N):\n" << err;
  EXPECT_LT(err.size(), 2000u) << "message too long";
}

void expect_refused(const Result& r, const std::string& what) {
  EXPECT_EQ(r.signal, 0) << what << ": killed by signal " << r.signal << "\n" << r.err;
  EXPECT_EQ(r.status, 2) << what << ": exit status " << r.status << "\n" << r.err;
  EXPECT_LT(r.seconds, kMaxSeconds) << what << ": took " << r.seconds << " s";
  EXPECT_EQ(r.err.find("AddressSanitizer"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("runtime error"), std::string::npos) << r.err;
}

bool empty_or_absent(const fs::path& d) {
  std::error_code ec;
  return !fs::exists(d, ec) || (fs::is_directory(d, ec) && fs::is_empty(d, ec));
}

class BadCase : public ::testing::TestWithParam<std::string> {};

TEST_P(BadCase, CheckRefuses) {
  const std::string file = (kCorpus / (GetParam() + ".toml")).string();
  const Result r = boomsph("check " + quote(file));
  expect_refused(r, "boomsph check " + file);
  expect_message(GetParam(), file, r.err);
}

TEST_P(BadCase, RunRefusesAndWritesNothing) {
  const std::string file = (kCorpus / (GetParam() + ".toml")).string();
  const fs::path tmp = scratch("run_" + GetParam());
  const fs::path out = tmp / "out";
  const Result r = boomsph("run " + quote(file) + " --out " + quote(out.string()));
  expect_refused(r, "boomsph run " + file);
  expect_message(GetParam(), file, r.err);
  EXPECT_TRUE(empty_or_absent(out)) << out << " was written";
  // an output folder that exists already stays empty too
  fs::create_directories(out);
  const Result r2 = boomsph("run " + quote(file) + " --out " + quote(out.string()));
  expect_refused(r2, "boomsph run " + file + " (existing --out)");
  EXPECT_TRUE(empty_or_absent(out)) << out << " was written";
  fs::remove_all(tmp);
}

std::string param_name(const ::testing::TestParamInfo<std::string>& info) { return info.param; }

INSTANTIATE_TEST_SUITE_P(Corpus, BadCase, ::testing::ValuesIn(corpus()), param_name);

TEST(BadInput, CorpusIsComplete) {
  const auto names = corpus();
  EXPECT_GE(names.size(), 45u);
  // every expectation belongs to a file that exists
  for (const auto& [name, what] : kExpected)
    EXPECT_TRUE(std::find(names.begin(), names.end(), name) != names.end()) << name << ".toml is missing";
  // the defects that must stay in the corpus
  for (const char* n : {"syntax_error", "wrong_type_dx", "missing_resolution", "negative_dx", "zero_dx", "nan_dx",
                        "inf_end", "unknown_key", "unknown_section", "phase_undefined", "phase_duplicate", "empty",
                        "not_utf8", "boom_outside_flume", "fluid_inside_walls", "too_many_particles",
                        "negative_layers", "bad_kernel_name", "cfl_out_of_range", "gauge_bad_type",
                        "gauge_phase_undefined", "box_max_below_min", "polygon_two_points",
                        "periodic_without_domain", "wavemaker_without_flume", "inlet_outside_flume",
                        "skirt_angle_out_of_range", "string_where_number", "array_where_table",
                        "table_where_array", "duplicate_key", "garbage_binary", "bom_garbage",
                        "extremely_long_line", "deeply_nested"})
    EXPECT_TRUE(std::find(names.begin(), names.end(), n) != names.end()) << n << ".toml is missing";
  // not_utf8.toml really holds bytes that are not UTF-8
  std::ifstream in(kCorpus / "not_utf8.toml", std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("\xff\xfe"), std::string::npos);
}

TEST(BadInput, FolderInsteadOfFile) {
  const fs::path tmp = scratch("folder");
  const fs::path dir = tmp / "case.toml";
  fs::create_directories(dir);
  const fs::path out = tmp / "out";
  for (const std::string& sub : {std::string("check ") + quote(dir.string()),
                                 "run " + quote(dir.string()) + " --out " + quote(out.string())}) {
    const Result r = boomsph(sub);
    expect_refused(r, "boomsph " + sub);
    EXPECT_NE(r.err.find(dir.string()), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("folder"), std::string::npos) << r.err;
  }
  EXPECT_TRUE(empty_or_absent(out));
  fs::remove_all(tmp);
}

TEST(BadInput, MissingFile) {
  const fs::path tmp = scratch("missing");
  const fs::path file = tmp / "no_such_case.toml";
  const fs::path out = tmp / "out";
  for (const std::string& sub : {std::string("check ") + quote(file.string()),
                                 "run " + quote(file.string()) + " --out " + quote(out.string())}) {
    const Result r = boomsph(sub);
    expect_refused(r, "boomsph " + sub);
    EXPECT_NE(r.err.find(file.string()), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("not found"), std::string::npos) << r.err;
  }
  EXPECT_TRUE(empty_or_absent(out));
  fs::remove_all(tmp);
}

// A tiny valid case (never run here: the folder is refused before anything is built).
const char* kTinyCase = R"(
[resolution]
dx = 0.05

[[phases]]
name = "water"
rho0 = 1000.0

[time]
end = 0.002
max_steps = 2

[[fluid]]
phase = "water"
min = [0.0, 0.0]
max = [1.0, 0.5]

[[walls]]
type = "box"
min = [0.0, 0.0]
max = [1.0, 1.0]
)";

TEST(BadInput, RunRefusesFolderHoldingAnotherRun) {
  const fs::path tmp = scratch("other_run");
  const fs::path file = tmp / "tiny.toml";
  std::ofstream(file) << kTinyCase;
  ASSERT_EQ(boomsph("check " + quote(file.string())).status, 0) << "the tiny case must be valid";
  for (const char* marker : {"summary.json", "checkpoint.bin", "timeseries.csv", "run.json"}) {
    const fs::path out = tmp / (std::string("out_") + marker);
    fs::create_directories(out);
    std::ofstream(out / marker) << "another run\n";
    const Result r = boomsph("run " + quote(file.string()) + " --out " + quote(out.string()) + " --no-progress");
    EXPECT_EQ(r.signal, 0);
    EXPECT_EQ(r.status, 4) << marker << ": " << r.err;
    EXPECT_LT(r.seconds, kMaxSeconds);
    EXPECT_NE(r.err.find(out.string()), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("--force"), std::string::npos) << r.err;
    // the other run is left as it was
    std::vector<std::string> held;
    for (const auto& e : fs::directory_iterator(out)) held.push_back(e.path().filename().string());
    EXPECT_EQ(held, std::vector<std::string>{marker});
    std::ifstream in(out / marker);
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, "another run");
  }
  // a bad case into a folder holding a run: bad input (2), and the run is kept
  {
    const fs::path out = tmp / "out_summary.json";
    const Result r = boomsph("run " + quote((kCorpus / "negative_dx.toml").string()) + " --out " +
                             quote(out.string()) + " --force");
    EXPECT_EQ(r.status, 2) << r.err;
    EXPECT_TRUE(fs::exists(out / "summary.json"));
  }
  fs::remove_all(tmp);
}

}  // namespace

// `boomsph critical --method stepped`: a key other than current.speed, a towed boom (its course is
// too short to hold each speed), a case without [current], and --step, --hold, --settle, --lo and
// --hi out of range are refused with exit 2 and a message naming them, before anything runs.
TEST(BadInput, CriticalSteppedOptions) {
  const fs::path tmp = scratch("stepped");
  const fs::path held = tmp / "current.toml", towed = tmp / "towed.toml", plain = tmp / "plain.toml";
  std::string text = tu::kTinyCurrentFlume;
  std::ofstream(held) << text;
  text.replace(text.find("speed = 0.0"), 11, "speed = 0.3\nx_end = 0.5");
  std::ofstream(towed) << text;
  std::ofstream(plain) << kTinyCase;
  for (const fs::path& f : {held, towed, plain})
    ASSERT_EQ(boomsph("check " + quote(f.string())).status, 0) << f << " must be valid";
  const fs::path out = tmp / "out";
  const std::string s = " --method stepped --out " + quote(out.string());
  const std::string h = quote(held.string());
  const std::vector<std::pair<std::string, std::string>> cases = {
      {h + " --param boom.skirt_angle", "--param current.speed, not boom.skirt_angle"},
      {h + " --param boom.speed", "towed boom's course is too short"},
      {quote(towed.string()) + " --param current.speed", "towed boom's course is too short"},
      {quote(plain.string()) + " --param current.speed", "needs a [current]"},
      {h + " --param current.speed --step 0", "--step must be positive"},
      {h + " --param current.speed --step -0.05", "--step must be positive"},
      {h + " --param current.speed --hold 0", "--hold must be positive"},
      {h + " --param current.speed --settle -1", "--settle must be at least 0"},
      {h + " --param current.speed --lo 0.5 --hi 0.2", "--hi (0.2) must be at least --lo (0.5)"},
      {h + " --param current.speed --lo -0.1", "--lo must be at least 0"}};
  for (const auto& [args, words] : cases) {
    const Result r = boomsph("critical " + args + s);
    expect_refused(r, "boomsph critical " + args);
    EXPECT_NE(r.err.find("boomsph: error: "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(words), std::string::npos) << args << ":\n" << r.err;
  }
  EXPECT_TRUE(empty_or_absent(out));
  fs::remove_all(tmp);
}
