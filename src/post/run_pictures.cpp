// The run's pictures: which states are drawn and when (output.pictures, output.picture_every,
// output.zoom), DIR/pictures/index.json, and the end of a run (animation, plots, notes, report).
#include "post/run_pictures.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "flume/simulation.hpp"
#include "io/case_file.hpp"
#include "io/json_file.hpp"
#include "io/output.hpp"
#include "post/report.hpp"

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace boomsph {

namespace detail {

std::string body_label_of(const Case& c) {
  if (c.boom.enabled && c.wavemaker.enabled) return "boom, flap";
  if (c.boom.enabled) return "boom";
  if (c.wavemaker.enabled) return "flap";
  return "moving body";
}

PictureInput input_of(const Simulation& sim) {
  const Case& c = sim.config();
  const Particles& P = sim.particles();
  PictureInput in;
  in.x = &P.x, in.y = &P.y, in.vx = &P.vx, in.vy = &P.vy, in.phase = &P.phase, in.kind = &P.kind;
  for (const auto& ph : c.phases) in.phase_names.push_back(ph.name);
  in.carrier = c.carrier_phase();
  in.dx = c.dx;
  in.h = c.h();
  in.time = sim.time();
  in.title = c.name;
  in.body_label = body_label_of(c);
  return in;
}

PictureOptions base_options(const Case& c) {
  PictureOptions o;
  o.arrow_phase = c.carrier_phase();
  if (o.arrow_phase < 0) {
    std::vector<std::string> names;
    for (const auto& ph : c.phases) names.push_back(ph.name);
    o.arrow_phase = water_phase_index(names);
  }
  return o;
}

PictureOptions zoom_options(const Case& c, const std::vector<double>& view) {
  PictureOptions o = base_options(c);
  o.view_auto = false;
  o.xmin = view[0], o.xmax = view[1], o.ymin = view[2], o.ymax = view[3];
  o.arrow_columns = 36;
  return o;
}

void warn(const std::string& file, const std::string& what) {
  fmt::print(stderr, "boomsph: warning: could not write {}: {}\n", file, what);
}

}  // namespace detail

namespace {

using detail::base_options;
using detail::input_of;
using detail::warn;

double pic_eps(const Case& c) { return std::max(1e-9 * std::max(c.t_end, 1e-30), 1e-6 * c.output_interval) + 1e-12; }

void write_picture_index(const std::string& dir, std::vector<PictureRecord> recs) {
  std::sort(recs.begin(), recs.end(), [](const PictureRecord& a, const PictureRecord& b) {
    if (a.time != b.time) return a.time < b.time;
    if (a.zoom != b.zoom) return !a.zoom;
    return a.file < b.file;
  });
  json j = json::array();
  for (const auto& r : recs) j.push_back({{"file", r.file}, {"time", r.time}, {"output", r.output}, {"zoom", r.zoom}});
  write_file_atomic(dir + "/pictures/index.json", j.dump(1) + "\n");
}

void add_picture_records(const std::string& dir, const std::vector<PictureRecord>& add) {
  auto recs = read_picture_index(dir);
  for (const auto& a : add) {
    recs.erase(std::remove_if(recs.begin(), recs.end(), [&](const PictureRecord& r) { return r.file == a.file; }),
               recs.end());
    recs.push_back(a);
  }
  write_picture_index(dir, recs);
}


// draw the current state: the full view and, if the case asks, the zoom. Never throws.
void draw_state(const std::string& dir, const Simulation& sim, const std::string& stem, long output) {
  const Case& c = sim.config();
  std::vector<PictureRecord> recs;
  try {
    fs::create_directories(dir + "/pictures");
  } catch (const std::exception& e) {
    warn(dir + "/pictures", e.what());
    return;
  }
  const PictureInput in = input_of(sim);
  const std::string full = "pictures/" + stem + ".png";
  try {
    render_png(in, base_options(c), dir + "/" + full);
    recs.push_back({full, sim.time(), output, false});
  } catch (const std::exception& e) {
    warn(dir + "/" + full, e.what());
  }
  const auto z = zoom_view(sim);
  if (z.size() == 4) {
    const std::string zf = "pictures/" + stem + "_zoom.png";
    try {
      const PictureOptions o = detail::zoom_options(c, z);
      PictureInput zi = in;
      zi.title = c.name + " (zoom)";
      render_png(zi, o, dir + "/" + zf);
      recs.push_back({zf, sim.time(), output, true});
    } catch (const std::exception& e) {
      warn(dir + "/" + zf, e.what());
    }
  }
  if (!recs.empty()) {
    try {
      add_picture_records(dir, recs);
    } catch (const std::exception& e) {
      warn(dir + "/pictures/index.json", e.what());
    }
  }
}

}  // namespace

std::vector<PictureRecord> read_picture_index(const std::string& dir) {
  std::vector<PictureRecord> out;
  const auto index = read_json_file(dir + "/pictures/index.json");
  if (!index || !index->is_array()) return out;
  const json& j = *index;
  for (const auto& e : j) {
    if (!e.is_object() || !e.contains("file") || !e["file"].is_string()) continue;
    PictureRecord r;
    r.file = e["file"].get<std::string>();
    r.time = e.value("time", 0.0);
    r.output = e.value("output", -1L);
    r.zoom = e.value("zoom", false);
    out.push_back(r);
  }
  std::sort(out.begin(), out.end(), [](const PictureRecord& a, const PictureRecord& b) {
    if (a.time != b.time) return a.time < b.time;
    if (a.zoom != b.zoom) return !a.zoom;
    return a.file < b.file;
  });
  return out;
}

std::vector<double> zoom_view(const Simulation& sim) {
  const Case& c = sim.config();
  if (c.zoom.size() != 4) return {};
  return c.zoom;
}

void render_run_pictures(const std::string& dir, const Simulation& sim, long output_index,
                         std::vector<double>& done) {
  try {
    const Case& c = sim.config();
    const double t = sim.time(), eps = pic_eps(c);
    if (output_index == 0) {
      // a fresh run: what an earlier run in this folder left of ours goes
      std::error_code ec;
      for (const char* f : {"report.html", "animation.mp4", "animation.png"}) fs::remove(dir + "/" + f, ec);
      fs::remove_all(dir + "/plots", ec);
      fs::remove_all(dir + "/pictures", ec);
    }
    const bool no_keys = c.picture_times.empty() && c.picture_every <= 0;
    bool want = no_keys && output_index == 0;
    if (c.picture_every > 0 && output_index % c.picture_every == 0) want = true;
    for (double tp : c.picture_times) {
      if (t < tp - eps) continue;
      const bool drawn = std::any_of(done.begin(), done.end(), [&](double d) { return d >= tp - eps; });
      if (!drawn) want = true;
    }
    const bool already = std::any_of(done.begin(), done.end(), [&](double d) { return std::abs(d - t) <= eps; });
    if (want && !already) {
      draw_state(dir, sim, fmt::format("pic_{:05d}", output_index), output_index);
      done.push_back(t);
    }
    if (c.animation && !c.snapshots) {
      // no snapshots to draw the animation from at the end: draw its frame now
      const std::string f = fmt::format("{}/pictures/frames/frame_{:05d}.png", dir, output_index);
      try {
        fs::create_directories(dir + "/pictures/frames");
        const PictureInput in = input_of(sim);
        render_png(in, detail::frame_options(c, auto_view(in)), f);
      } catch (const std::exception& e) {
        warn(f, e.what());
      }
    }
  } catch (const std::exception& e) {
    fmt::print(stderr, "boomsph: warning: pictures at t = {:.6g} s: {}\n", sim.time(), e.what());
  } catch (...) {
    fmt::print(stderr, "boomsph: warning: pictures at t = {:.6g} s failed\n", sim.time());
  }
}

void finish_run_pictures(const std::string& dir, const Simulation& sim,
                         const std::vector<std::pair<double, std::string>>& snapshots) {
  std::vector<std::string> notes;
  const Case& c = sim.config();
  // without output.pictures / output.picture_every: the first and the last state
  try {
    if (c.picture_times.empty() && c.picture_every <= 0) {
      const auto recs = read_picture_index(dir);
      const double eps = pic_eps(c);
      const bool have = std::any_of(recs.begin(), recs.end(), [&](const PictureRecord& r) {
        return std::abs(r.time - sim.time()) <= eps;
      });
      if (!have) {
        const long idx = snapshots.empty() ? -1 : static_cast<long>(snapshots.size()) - 1;
        draw_state(dir, sim, idx >= 0 ? fmt::format("pic_{:05d}", idx) : std::string("pic_final"), idx);
      }
    }
  } catch (const std::exception& e) {
    fmt::print(stderr, "boomsph: warning: final picture: {}\n", e.what());
  }
  if (c.animation) {
    try {
      detail::make_animation(dir, sim, snapshots, notes);
    } catch (const std::exception& e) {
      warn(dir + "/animation", e.what());
      notes.push_back(fmt::format("The animation failed: {}", e.what()));
    }
  }
  try {
    detail::make_plots(dir, sim, notes);
  } catch (const std::exception& e) {
    warn(dir + "/plots", e.what());
    notes.push_back(fmt::format("The plots failed: {}", e.what()));
  }
  try {
    json j = notes;
    fs::create_directories(dir + "/pictures");
    write_file_atomic(dir + "/pictures/notes.json", j.dump(1) + "\n");
  } catch (const std::exception& e) {
    warn(dir + "/pictures/notes.json", e.what());
  }
  try {
    write_run_report(dir);
  } catch (const std::exception& e) {
    warn(dir + "/report.html", e.what());
  }
}

}  // namespace boomsph
