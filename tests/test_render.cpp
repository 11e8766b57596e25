// Pictures: size, colours, the APNG writer, and the pictures a real (tiny) run draws.
#include <cairo.h>
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <set>
#include <sstream>
#include <utility>
#include <vector>

#include "core/errors.hpp"
#include "io/output.hpp"
#include "post/png.hpp"
#include "post/process.hpp"
#include "post/render.hpp"

#include "test_util.hpp"

namespace fs = std::filesystem;
using namespace boomsph;

namespace {

std::string temp_dir(const std::string& tag) {
  std::string tmpl = (fs::temp_directory_path() / ("boomsph-" + tag + "-XXXXXX")).string();
  if (!::mkdtemp(tmpl.data())) ADD_FAILURE() << "mkdtemp failed";
  return tmpl;
}

struct TempDir {
  std::string path;
  explicit TempDir(const std::string& tag) : path(temp_dir(tag)) {}
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

using tu::slurp;

// A scene: a tank with water, two oils on top, walls and a small body.
struct Scene {
  std::vector<double> x, y, vx, vy;
  std::vector<std::int16_t> phase;
  std::vector<std::uint8_t> kind;
  std::vector<std::string> names{"water", "light oil", "heavy oil"};
  double dx = 0.02;
  void add(double x_, double y_, double u, double v, int ph, int k) {
    x.push_back(x_), y.push_back(y_), vx.push_back(u), vy.push_back(v);
    phase.push_back(static_cast<std::int16_t>(ph)), kind.push_back(static_cast<std::uint8_t>(k));
  }
  explicit Scene(double width = 2.0, double depth = 0.5, double dx_ = 0.02) : dx(dx_) {
    const int nx = static_cast<int>(width / dx), ny = static_cast<int>(depth / dx);
    for (int i = 0; i < nx; ++i)
      for (int j = 0; j < ny; ++j) {
        const double px = (i + 0.5) * dx, py = (j + 0.5) * dx;
        int ph = 0;
        if (j >= ny - 3) ph = px < width / 2 ? 1 : 2;
        // a vortex in the water
        const double cx = px - width / 2, cy = py - depth / 2;
        add(px, py, -cy, cx, ph, 0);
      }
    for (int l = 1; l <= 3; ++l) {
      for (int i = -l; i < nx + l; ++i) add((i + 0.5) * dx, (0.5 - l) * dx, 0, 0, -1, 1);
      for (int j = 0; j < ny + 10; ++j) {
        add((0.5 - l) * dx, (j + 0.5) * dx, 0, 0, -1, 1);
        add((nx - 0.5 + l) * dx, (j + 0.5) * dx, 0, 0, -1, 1);
      }
    }
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 12; ++j) add(0.7 * width + i * dx, depth - 0.2 + j * dx, 0, 0, -1, 2);
  }
  PictureInput input() const {
    PictureInput in;
    in.x = &x, in.y = &y, in.vx = &vx, in.vy = &vy, in.phase = &phase, in.kind = &kind;
    in.phase_names = names;
    in.dx = dx;
    in.h = 1.3 * dx;
    in.time = 1.25;
    in.title = "scene";
    in.body_label = "boom";
    return in;
  }
};

struct Image {
  int w = 0, h = 0;
  std::map<std::uint32_t, long> counts;  // 0xRRGGBB -> pixels
  std::vector<std::uint32_t> pixels;     // 0xRRGGBB, row by row
  std::uint32_t at(int i, int j) const { return pixels.at(static_cast<std::size_t>(j) * static_cast<std::size_t>(w) + static_cast<std::size_t>(i)); }
};

Image image_of(cairo_surface_t* s, const std::string& what) {
  Image im;
  if (cairo_surface_status(s) != CAIRO_STATUS_SUCCESS) {
    cairo_surface_destroy(s);
    ADD_FAILURE() << what << ": not a readable PNG";
    return im;
  }
  im.w = cairo_image_surface_get_width(s);
  im.h = cairo_image_surface_get_height(s);
  const auto* d = cairo_image_surface_get_data(s);
  const int stride = cairo_image_surface_get_stride(s);
  for (int j = 0; j < im.h; ++j) {
    const auto* row = reinterpret_cast<const std::uint32_t*>(d + static_cast<std::size_t>(j) * stride);
    for (int i = 0; i < im.w; ++i) {
      ++im.counts[row[i] & 0xFFFFFF];
      im.pixels.push_back(row[i] & 0xFFFFFF);
    }
  }
  cairo_surface_destroy(s);
  return im;
}

Image load_png(const std::string& path) { return image_of(cairo_image_surface_create_from_png(path.c_str()), path); }

// a PNG file's bytes decoded
Image decode_png(const std::string& data) {
  struct Reader {
    const std::string* s;
    std::size_t pos = 0;
  } r{&data};
  auto read = [](void* closure, unsigned char* out, unsigned int length) -> cairo_status_t {
    auto* rd = static_cast<Reader*>(closure);
    if (rd->pos + length > rd->s->size()) return CAIRO_STATUS_READ_ERROR;
    std::copy_n(rd->s->data() + rd->pos, length, reinterpret_cast<char*>(out));
    rd->pos += length;
    return CAIRO_STATUS_SUCCESS;
  };
  return image_of(cairo_image_surface_create_from_png_stream(read, &r), "PNG data");
}

std::uint32_t key(Rgb c) { return (std::uint32_t{c.r} << 16) | (std::uint32_t{c.g} << 8) | c.b; }

std::uint32_t be32(const std::string& s, std::size_t p) {
  return (std::uint32_t{static_cast<unsigned char>(s[p])} << 24) | (std::uint32_t{static_cast<unsigned char>(s[p + 1])} << 16) |
         (std::uint32_t{static_cast<unsigned char>(s[p + 2])} << 8) | std::uint32_t{static_cast<unsigned char>(s[p + 3])};
}

std::uint32_t crc32(const std::string& s) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (unsigned char b : s) {
    c ^= b;
    for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
  }
  return ~c;
}

int sh(const std::string& cmd) {
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

const char* kTinyFlume = R"toml(
[case]
name = "tiny-flume"
description = "A tiny flume for the picture tests"
[resolution]
dx = 0.05
[[phases]]
name = "water"
rho0 = 1000.0
nu = 1.0e-6
[[phases]]
name = "light oil"
rho0 = 850.0
nu = 3.32e-6
[[phases]]
name = "heavy oil"
rho0 = 995.0
nu = 3.0e-2
[time]
end = 0.06
output_interval = 0.02
[output]
pictures = [0.0, 0.03]
zoom = [0.8, 1.8, 0.0, 0.7]
animation = true
[flume]
length = 2.0
depth = 0.4
wall_height = 0.7
layers = 2
[[slick]]
phase = "light oil"
min = [0.4, 0.4]
max = [0.7, 0.5]
[[slick]]
phase = "heavy oil"
min = [0.7, 0.4]
max = [1.0, 0.5]
[boom]
x0 = 1.4
float_width = 0.15
float_height = 0.2
skirt_length = 0.2
speed = 0.5
ramp = 0.05
x_end = 0.5
)toml";

}  // namespace

TEST(RenderColours, DistinctAndWaterLightBlue) {
  const std::vector<std::string> names{"water", "light oil", "heavy oil", "crude", "diesel"};
  std::set<std::uint32_t> seen;
  for (int p = 0; p < static_cast<int>(names.size()); ++p) seen.insert(key(phase_colour(names, p)));
  seen.insert(key(wall_colour()));
  seen.insert(key(body_colour()));
  EXPECT_EQ(seen.size(), names.size() + 2);
  const Rgb w = phase_colour(names, 0);
  EXPECT_GT(w.b, w.r);  // blue
  EXPECT_GT(w.b, 200);  // light
  EXPECT_EQ(water_phase_index({"oil", "sea water"}), 1);
  // "heavy" gets the brown tone, "light" the orange one, whatever their order
  EXPECT_EQ(phase_colour({"water", "heavy oil"}, 1), phase_colour({"water", "light oil", "heavy oil"}, 2));
}

TEST(Render, PictureHasExpectedSizeAndEveryPhaseColour) {
  TempDir td("render");
  const Scene sc;
  const PictureInput in = sc.input();
  PictureOptions opt;
  const std::string f = td.path + "/p.png";
  render_png(in, opt, f);
  const auto [w, h] = picture_size(in, opt);
  const Image im = load_png(f);
  EXPECT_EQ(im.w, w);
  EXPECT_EQ(im.h, h);
  EXPECT_EQ(w, opt.width);
  EXPECT_LT(h, w);  // a 2 m x 0.5 m tank is wide
  EXPECT_EQ(w % 2, 0);
  EXPECT_EQ(h % 2, 0);
  for (int p = 0; p < 3; ++p) EXPECT_GT(im.counts.count(key(phase_colour(sc.names, p))), 0u) << sc.names[static_cast<std::size_t>(p)];
  const auto wall = im.counts.find(key(wall_colour()));
  const auto body = im.counts.find(key(body_colour()));
  ASSERT_NE(wall, im.counts.end());
  ASSERT_NE(body, im.counts.end());
  EXPECT_GT(body->second, 100);
  EXPECT_GT(im.counts.at(0x000000), 200);  // arrows, axes and text
  // water covers most of the plot: the lattice leaves no holes
  EXPECT_GT(im.counts.at(key(phase_colour(sc.names, 0))), w * h / 4);
}

TEST(Render, AspectRatioIsKept) {
  const Scene sc;
  PictureInput in = sc.input();
  PictureOptions opt;
  opt.view_auto = false;
  opt.xmin = 0, opt.xmax = 1, opt.ymin = 0, opt.ymax = 2;  // tall: the height is capped, the width follows
  const auto [w, h] = picture_size(in, opt);
  EXPECT_LE(h, opt.max_height);
  EXPECT_LT(w, opt.width);
  opt.ymax = 0.5;  // wide
  const auto [w2, h2] = picture_size(in, opt);
  EXPECT_EQ(w2, opt.width);
  EXPECT_LT(h2, h);
  // the size does not depend on the velocities (frames of one animation share it)
  Scene moving = sc;
  for (double& v : moving.vx) v *= 100;
  EXPECT_EQ(picture_size(moving.input(), opt), picture_size(in, opt));
}

// Empty and degenerate inputs still give a whole picture: a PNG of the size picture_size says,
// the one particle drawn where it is (in the middle of its auto view), a NaN particle not at all.
TEST(Render, EmptyAndDegenerateInputsGiveAWholePicture) {
  PictureInput in;
  PictureOptions opt;
  const std::string empty = render_png_data(in, opt);
  ASSERT_GT(empty.size(), 8u);
  EXPECT_EQ(empty.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  const Image e = decode_png(empty);
  EXPECT_EQ(std::make_pair(e.w, e.h), picture_size(in, opt));
  EXPECT_EQ(e.counts.count(key(phase_colour({"water"}, 0))), 0u);  // nothing drawn in the plot
  EXPECT_GT(e.counts.at(0xFFFFFF), e.w * e.h / 2);                 // a white picture with a frame and text
  std::vector<double> x{1.0}, y{1.0}, v{0.0};
  std::vector<std::int16_t> ph{0};
  std::vector<std::uint8_t> k{0};
  in.x = &x, in.y = &y, in.vx = &v, in.vy = &v, in.phase = &ph, in.kind = &k;
  in.phase_names = {"water"};
  const Image one = decode_png(render_png_data(in, opt));
  EXPECT_EQ(std::make_pair(one.w, one.h), picture_size(in, opt));
  // the auto view is the particle +- dx, so its disc (radius 0.71 dx) fills the plot's middle,
  // about the picture's middle too (the y labels shift the plot right by 1.6 font sizes)
  EXPECT_EQ(one.at(one.w / 2, one.h / 2), key(phase_colour(in.phase_names, 0)));
  EXPECT_GT(one.counts.at(key(phase_colour(in.phase_names, 0))), one.w * one.h / 10);
  x[0] = std::numeric_limits<double>::quiet_NaN();
  const Image nan = decode_png(render_png_data(in, opt));
  EXPECT_EQ(std::make_pair(nan.w, nan.h), picture_size(in, opt));
  // no disc: the water colour is only the legend's swatch, a font size square (20 px at 1600 px wide)
  const auto swatch = nan.counts.find(key(phase_colour(in.phase_names, 0)));
  ASSERT_NE(swatch, nan.counts.end());
  EXPECT_LE(swatch->second, 20 * 20);
}

TEST(Render, ZoomWindowShowsOnlyItsPart) {
  const Scene sc;
  PictureInput in = sc.input();
  PictureOptions opt;
  opt.view_auto = false;
  opt.xmin = 0.1, opt.xmax = 0.6, opt.ymin = 0.0, opt.ymax = 0.3;  // deep water, left half: no oil, no body
  TempDir td("zoom");
  render_png(in, opt, td.path + "/z.png");
  const Image im = load_png(td.path + "/z.png");
  EXPECT_GT(im.counts.count(key(phase_colour(sc.names, 0))), 0u);
  EXPECT_EQ(im.counts.count(key(body_colour())), 0u);
}

TEST(Render, WritesAValidAnimatedPng) {
  TempDir td("apng");
  std::vector<std::string> files;
  Scene sc;
  PictureOptions opt;
  opt.width = 400;
  for (int k = 0; k < 3; ++k) {
    PictureInput in = sc.input();
    in.time = 0.1 * k;
    files.push_back(fmt::format("{}/f{}.png", td.path, k));
    render_png(in, opt, files.back());
  }
  const std::string out = td.path + "/a.png";
  EXPECT_EQ(write_apng(files, 5, out), 3);
  const std::string s = slurp(out);
  ASSERT_GT(s.size(), 8u);
  EXPECT_EQ(s.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  std::size_t p = 8;
  std::vector<std::string> types;
  std::vector<std::uint32_t> seq;
  std::uint32_t frames = 0;
  while (p + 12 <= s.size()) {
    const std::uint32_t n = be32(s, p);
    ASSERT_LE(p + 12 + n, s.size());
    const std::string type = s.substr(p + 4, 4), body = s.substr(p + 8, n);
    EXPECT_EQ(be32(s, p + 8 + n), crc32(type + body)) << type;
    types.push_back(type);
    if (type == "acTL") frames = be32(body, 0);
    if (type == "fcTL" || type == "fdAT") seq.push_back(be32(body, 0));
    p += 12 + n;
  }
  EXPECT_EQ(p, s.size());
  ASSERT_GE(types.size(), 6u);
  EXPECT_EQ(types[0], "IHDR");
  EXPECT_EQ(types[1], "acTL");
  EXPECT_EQ(types.back(), "IEND");
  EXPECT_EQ(frames, 3u);
  for (std::size_t k = 0; k < seq.size(); ++k) EXPECT_EQ(seq[k], k);
  // still a plain PNG for a reader that ignores the animation: the first frame
  const Image im = load_png(out);
  EXPECT_EQ(im.w, picture_size(sc.input(), opt).first);
  EXPECT_THROW(write_apng({td.path + "/missing.png"}, 5, td.path + "/b.png"), IoError);
}

TEST(Render, FindsProgramsOnPath) {
  EXPECT_FALSE(find_on_path("sh").empty());
  EXPECT_TRUE(find_on_path("no-such-program-boomsph").empty());
  EXPECT_EQ(run_program({"sh", "-c", "exit 7"}, "", 10), 7);
  EXPECT_EQ(run_program({"no-such-program-boomsph"}, "", 10), -1);
  EXPECT_EQ(run_program({"sleep", "5"}, "", 0.2), 124);
}

// Not a timing assertion: prints how long a 100 000-particle picture takes.
TEST(Render, HundredThousandParticlesTiming) {
  Scene sc(18.0, 2.5, 0.0212);  // the paper's flume at about 100 000 fluid particles
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  for (double& v : sc.vx) v += u(rng);
  const PictureInput in = sc.input();
  PictureOptions opt;
  TempDir td("bench");
  render_png(in, opt, td.path + "/warm.png");
  const int reps = 3;
  const auto t0 = std::chrono::steady_clock::now();
  for (int r = 0; r < reps; ++r) render_png(in, opt, td.path + "/b.png");
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / reps;
  std::printf("[ timing   ] %zu particles: %.3f s per %dx%d picture\n", sc.x.size(), s,
              picture_size(in, opt).first, picture_size(in, opt).second);
  EXPECT_GT(sc.x.size(), 100000u);
}

// A real run: pictures at the listed times (full view and zoom), frames, animation, index.
TEST(RenderRun, TinyFlumeDrawsListedPicturesOnceAndAnAnimation) {
  TempDir td("run");
  const std::string cs = td.path + "/tiny.toml";
  std::ofstream(cs) << kTinyFlume;
  const std::string out = td.path + "/out";
  // without ffmpeg on PATH the animation must be an APNG
  ASSERT_EQ(sh(fmt::format("PATH=/nonexistent-boomsph '{}' run '{}' --out '{}' --no-progress --threads 1 --set time.end=0.04 > '{}/log' 2>&1",
                           BOOMSPH_EXE, cs, out, td.path)),
            0)
      << slurp(td.path + "/log");
  const auto recs = read_picture_index(out);
  // pictures = [0, 0.03] with outputs every 0.02 s: drawn at t = 0 and t = 0.04, each with its zoom
  ASSERT_EQ(recs.size(), 4u);
  EXPECT_NEAR(recs[0].time, 0.0, 1e-9);
  EXPECT_FALSE(recs[0].zoom);
  EXPECT_TRUE(recs[1].zoom);
  EXPECT_NEAR(recs[2].time, 0.04, 1e-9);
  for (const auto& r : recs) {
    EXPECT_TRUE(fs::exists(out + "/" + r.file)) << r.file;
    const Image im = load_png(out + "/" + r.file);
    EXPECT_GT(im.w, 100);
    EXPECT_GT(im.counts.count(key(phase_colour({"water", "light oil", "heavy oil"}, 0))), 0u);
    if (!r.zoom) {
      EXPECT_GT(im.counts.count(key(phase_colour({"water", "light oil", "heavy oil"}, 1))), 0u);
      EXPECT_GT(im.counts.count(key(phase_colour({"water", "light oil", "heavy oil"}, 2))), 0u);
      EXPECT_GT(im.counts.count(key(wall_colour())), 0u);
    }
    EXPECT_GT(im.counts.count(key(body_colour())), 0u);
  }
  EXPECT_TRUE(fs::exists(out + "/animation.png"));
  EXPECT_FALSE(fs::exists(out + "/pictures/frames"));  // frames go once the animation is made
  EXPECT_TRUE(fs::exists(out + "/report.html"));
}

TEST(RenderRun, ResumedRunDoesNotDrawAgain) {
  TempDir td("resume");
  const std::string cs = td.path + "/tiny.toml";
  std::ofstream(cs) << kTinyFlume;
  const std::string out = td.path + "/out";
  const std::string sets =
      "--set output.animation=false --set output.pictures=[0.0,0.01] --set output.zoom=[] --set time.end=0.04";
  // (no plots: they are not what this test is about, and they take a while)
  const std::string env = "PATH=/nonexistent-boomsph BOOMSPH_PLOT_SCRIPT=/nonexistent-boomsph/plot.py";
  // stop (as if by SIGTERM) after the second output and the picture at t = 0.02
  const int rc = sh(fmt::format("{} '{}' run '{}' --out '{}' --no-progress --threads 1 {} --stop-after-steps 70 > '{}/log' 2>&1", env,
                                BOOMSPH_EXE, cs, out, sets, td.path));
  ASSERT_EQ(rc, 143) << slurp(td.path + "/log");
  const auto before = read_picture_index(out);
  ASSERT_EQ(before.size(), 2u) << slurp(out + "/pictures/index.json");
  struct stat st1 {};
  ASSERT_EQ(::stat((out + "/" + before[1].file).c_str(), &st1), 0);
  ASSERT_EQ(sh(fmt::format("{} '{}' resume '{}' --no-progress --threads 1 > '{}/log2' 2>&1", env, BOOMSPH_EXE, out, td.path)),
            0)
      << slurp(td.path + "/log2");
  const auto after = read_picture_index(out);
  ASSERT_EQ(after.size(), 2u);
  struct stat st2 {};
  ASSERT_EQ(::stat((out + "/" + after[1].file).c_str(), &st2), 0);
  EXPECT_EQ(st1.st_ino, st2.st_ino) << "the picture was drawn again after the resume";
  EXPECT_TRUE(fs::exists(out + "/report.html"));
}

// `boomsph picture`: a run's state drawn after the run from its snapshots, at the first snapshot at
// or after the time asked, and clear refusals (exit 2 or 4) for a time past the last snapshot, a
// zoom the case does not set, a window that is not one, a folder that holds no run.
TEST(RenderRun, PictureCommandDrawsASnapshotAfterTheRun) {
  TempDir td("picture");
  const std::string cs = td.path + "/tiny.toml";
  std::ofstream(cs) << kTinyFlume;
  const std::string out = td.path + "/out";
  const std::string env = "PATH=/nonexistent-boomsph BOOMSPH_PLOT_SCRIPT=/nonexistent-boomsph/plot.py";
  ASSERT_EQ(sh(fmt::format("{} '{}' run '{}' --out '{}' --no-progress --threads 1 --set output.animation=false "
                           "--set output.zoom=[] --set time.end=0.04 > '{}/log' 2>&1",
                           env, BOOMSPH_EXE, cs, out, td.path)),
            0)
      << slurp(td.path + "/log");
  const std::string png = td.path + "/at.png";
  // outputs every 0.02 s: --time 0.03 draws the snapshot at t = 0.04
  ASSERT_EQ(sh(fmt::format("'{}' picture '{}' --time 0.03 --width 400 -o '{}' > '{}/plog' 2>&1", BOOMSPH_EXE, out, png,
                           td.path)),
            0)
      << slurp(td.path + "/plog");
  EXPECT_NE(slurp(td.path + "/plog").find("t = 0.04 s"), std::string::npos) << slurp(td.path + "/plog");
  const Image im = load_png(png);
  EXPECT_EQ(im.w, 400);
  EXPECT_GT(im.counts.count(key(phase_colour({"water", "light oil", "heavy oil"}, 0))), 0u);
  EXPECT_GT(im.counts.count(key(body_colour())), 0u);
  // a window: only its part of the flume, the same width
  const std::string zpng = td.path + "/view.png";
  ASSERT_EQ(sh(fmt::format("'{}' picture '{}' --time 0 --view 0,0.1,0,0.1 --width 300 -o '{}' > '{}/plog' 2>&1",
                           BOOMSPH_EXE, out, zpng, td.path)),
            0)
      << slurp(td.path + "/plog");
  EXPECT_EQ(load_png(zpng).w, 300);
  auto refused = [&](const std::string& args, int rc, const std::string& words) {
    const int got = sh(fmt::format("'{}' picture {} -o '{}/no.png' > '{}/elog' 2>&1", BOOMSPH_EXE, args, td.path, td.path));
    const std::string log = slurp(td.path + "/elog");
    EXPECT_EQ(got, rc) << args << ": " << log;
    EXPECT_NE(log.find(words), std::string::npos) << args << ": " << log;
    EXPECT_FALSE(fs::exists(td.path + "/no.png")) << args;
  };
  refused(fmt::format("'{}' --time 5", out), 2, "the last is at t = 0.04 s");
  refused(fmt::format("'{}' --time 0 --zoom", out), 2, "sets no output.zoom");
  refused(fmt::format("'{}' --time 0 --view 1,0,0,1", out), 2, "xmin < xmax");
  refused(fmt::format("'{}' --time 0 --view 0,1,a,1", out), 2, "'a' is not a number");
  refused(fmt::format("'{}' --time 0", td.path), 4, "is not a run folder");
}
