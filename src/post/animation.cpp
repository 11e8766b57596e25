// A run's animation: frames drawn from its snapshots (or during the run), assembled into an MP4
// by ffmpeg, else into an animated PNG (png.cpp).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/errors.hpp"
#include "flume/simulation.hpp"
#include "io/case_file.hpp"
#include "io/output.hpp"
#include "post/png.hpp"
#include "post/process.hpp"
#include "post/run_pictures.hpp"

namespace fs = std::filesystem;

namespace boomsph {

namespace {

using detail::body_label_of;

// a snapshot read back, in the shapes PictureInput points to
struct FrameData {
  std::vector<double> x, y, vx, vy;
  std::vector<std::int16_t> phase;
  std::vector<std::uint8_t> kind;
  double time = 0;
  explicit FrameData(const Snapshot& s) : x(s.x), y(s.y), time(s.time) {
    const std::size_t n = x.size();
    auto get = [&](const char* k) -> const std::vector<double>* {
      auto it = s.scalars.find(k);
      return it != s.scalars.end() && it->second.size() == n ? &it->second : nullptr;
    };
    const auto *u = get("velx"), *v = get("vely"), *p = get("phase"), *k = get("kind");
    if (u) vx = *u;
    else vx.assign(n, 0.0);
    if (v) vy = *v;
    else vy.assign(n, 0.0);
    phase.resize(n);
    kind.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      phase[i] = p ? static_cast<std::int16_t>((*p)[i]) : 0;
      kind[i] = k ? static_cast<std::uint8_t>((*k)[i]) : 0;
    }
  }
  PictureInput input(const Case& c) const {
    PictureInput in;
    in.x = &x, in.y = &y, in.vx = &vx, in.vy = &vy, in.phase = &phase, in.kind = &kind;
    for (const auto& ph : c.phases) in.phase_names.push_back(ph.name);
    in.carrier = c.carrier_phase();
    in.dx = c.dx;
    in.h = c.h();
    in.time = time;
    in.title = c.name;
    in.body_label = body_label_of(c);
    return in;
  }
};

std::array<double, 4> union_view(const std::array<double, 4>& a, const std::array<double, 4>& b) {
  return {std::min(a[0], b[0]), std::max(a[1], b[1]), std::min(a[2], b[2]), std::max(a[3], b[3])};
}

}  // namespace

namespace detail {

PictureOptions frame_options(const Case& c, const std::array<double, 4>& view) {
  PictureOptions o = base_options(c);
  o.width = 960;
  o.max_height = 720;
  o.arrow_columns = 40;
  o.view_auto = false;
  o.xmin = view[0], o.xmax = view[1], o.ymin = view[2], o.ymax = view[3];
  return o;
}

// the animation from the run's snapshots (or, without snapshots, the frames drawn during the run)
void make_animation(const std::string& dir, const Simulation& sim,
                    const std::vector<std::pair<double, std::string>>& snaps, std::vector<std::string>& notes) {
  const Case& c = sim.config();
  const std::string fdir = dir + "/pictures/frames";
  std::vector<std::string> frames;
  if (!snaps.empty()) {
    fs::remove_all(fdir);
    fs::create_directories(fdir);
    const std::size_t stride = (snaps.size() + 399) / 400;  // at most 400 frames
    std::vector<std::size_t> pick;
    for (std::size_t k = 0; k < snaps.size(); k += stride) pick.push_back(k);
    if (pick.back() != snaps.size() - 1) pick.push_back(snaps.size() - 1);
    std::array<double, 4> view = auto_view(input_of(sim));
    try {
      const FrameData f0(read_vtu(dir + "/" + snaps.front().second));
      view = union_view(view, auto_view(f0.input(c)));
    } catch (const std::exception&) {
      // the frame loop reports it
    }
    const PictureOptions opt = frame_options(c, view);
    std::vector<std::string> errs(pick.size()), files(pick.size());
    const long nf = static_cast<long>(pick.size());
#pragma omp parallel for schedule(dynamic, 1)
    for (long k = 0; k < nf; ++k) {
      const auto ku = static_cast<std::size_t>(k);
      const std::string out = fmt::format("{}/frame_{:05d}.png", fdir, k);
      try {
        const FrameData f(read_vtu(dir + "/" + snaps[pick[ku]].second));
        render_png(f.input(c), opt, out);
        files[ku] = out;
      } catch (const std::exception& e) {
        errs[ku] = e.what();
      } catch (...) {
        errs[ku] = "unknown error";
      }
    }
    for (std::size_t k = 0; k < pick.size(); ++k) {
      if (!errs[k].empty()) warn(fmt::format("{}/frame_{:05d}.png", fdir, k), errs[k]);
      if (!files[k].empty()) frames.push_back(files[k]);
    }
  } else {
    std::error_code ec;
    if (fs::is_directory(fdir, ec))
      for (const auto& e : fs::directory_iterator(fdir, ec))
        if (e.path().extension() == ".png") frames.push_back(e.path().string());
    std::sort(frames.begin(), frames.end());
  }
  if (frames.empty()) {
    notes.push_back("No animation: there were no frames to animate.");
    return;
  }
  const int fps = std::clamp(static_cast<int>(std::lround(static_cast<double>(frames.size()) / 10.0)), 4, 25);
  std::error_code ec;
  const std::string ffmpeg = find_on_path("ffmpeg");
  if (!ffmpeg.empty()) {
    // ffmpeg wants consecutive numbers: link or copy the frames in order
    const std::string seq = dir + "/pictures/frames_seq";
    fs::remove_all(seq, ec);
    fs::create_directories(seq);
    for (std::size_t k = 0; k < frames.size(); ++k) {
      const std::string f = fmt::format("{}/f_{:05d}.png", seq, k);
      fs::create_hard_link(frames[k], f, ec);
      if (ec) fs::copy_file(frames[k], f, fs::copy_options::overwrite_existing, ec);
    }
    const std::string tmp = dir + "/animation.tmp.mp4";
    const std::string log = dir + "/pictures/ffmpeg.log";
    fs::remove(log, ec);
    const int rc = run_program({ffmpeg, "-y", "-nostdin", "-loglevel", "error", "-framerate", std::to_string(fps), "-i",
                                seq + "/f_%05d.png", "-vf", "scale=trunc(iw/2)*2:trunc(ih/2)*2,format=yuv420p",
                                "-c:v", "libx264", "-movflags", "+faststart", tmp},
                               log, 600);
    fs::remove_all(seq, ec);
    if (rc == 0 && fs::exists(tmp, ec) && fs::file_size(tmp, ec) > 0) {
      fs::rename(tmp, dir + "/animation.mp4");
      fs::remove(dir + "/animation.png", ec);
      fs::remove(log, ec);
      fs::remove_all(fdir, ec);
      return;
    }
    fs::remove(tmp, ec);
    fmt::print(stderr, "boomsph: warning: ffmpeg failed (exit {}, see {}); writing an animated PNG instead\n", rc, log);
    notes.push_back(fmt::format("ffmpeg failed (exit {}); the animation is an animated PNG instead.", rc));
  } else {
    notes.push_back("ffmpeg is not on PATH: the animation is an animated PNG (APNG), not an MP4.");
  }
  try {
    write_apng(frames, fps, dir + "/animation.png");
    fs::remove(dir + "/animation.mp4", ec);
    fs::remove_all(fdir, ec);
  } catch (const std::exception& e) {
    warn(dir + "/animation.png", e.what());
    notes.push_back(fmt::format("No animation file: {}. The frames are in pictures/frames/.", e.what()));
  }
}

}  // namespace detail

double render_snapshot_png(const Case& c, const std::string& run_dir, double time, const std::vector<double>& view,
                           int width, const std::string& path) {
  const std::string pvd = run_dir + "/snapshots.pvd";
  if (!fs::exists(pvd)) throw IoError(fmt::format("{}: not found ({} holds no snapshots)", pvd, run_dir));
  const auto snaps = read_pvd(pvd);
  if (snaps.empty()) throw IoError(fmt::format("{}: lists no snapshot", pvd));
  // the first snapshot at or after `time` (a relative slack of 1e-6 for the pvd's rounded times)
  const double eps = 1e-6 * std::max(1.0, std::abs(time));
  auto it = std::find_if(snaps.begin(), snaps.end(), [&](const auto& s) { return s.first >= time - eps; });
  if (it == snaps.end())
    throw CaseError(fmt::format("--time {}: {} holds no snapshot at or after it (the last is at t = {:.6g} s)", time,
                                run_dir, snaps.back().first));
  const FrameData f(read_vtu(run_dir + "/" + it->second));
  PictureOptions o = view.size() == 4 ? detail::zoom_options(c, view) : detail::base_options(c);
  o.width = width;
  render_png(f.input(c), o, path);
  return f.time;
}

}  // namespace boomsph
