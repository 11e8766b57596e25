#pragma once
// Pictures of a run (PNG through Cairo), drawn by the program itself: one picture (render.cpp),
// the run's pictures and its end (run_pictures.cpp: animation.cpp, plots.cpp, report.cpp).
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace boomsph {

class Simulation;
struct Case;

/// What to draw: particle arrays (not owned) and how.
struct PictureInput {
  const std::vector<double>* x = nullptr;
  const std::vector<double>* y = nullptr;
  const std::vector<double>* vx = nullptr;
  const std::vector<double>* vy = nullptr;
  const std::vector<std::int16_t>* phase = nullptr;  // fluid phase index, -1 for solids
  const std::vector<std::uint8_t>* kind = nullptr;   // 0 fluid, 1 wall, 2 body
  std::vector<std::string> phase_names;
  int carrier = -1;     // the carrier phase (the water); -1: the phase whose name holds "water"
  double dx = 0.01;     // particle spacing (dot size)
  double h = 0.013;     // smoothing length (velocity interpolation radius)
  double time = 0;
  std::string title;
  std::string body_label = "moving body";  // legend entry for kind 2 particles (e.g. "boom")
};

struct PictureOptions {
  int width = 1600;          // pixels; the height follows the view's aspect ratio
  int max_height = 1200;
  bool view_auto = true;     // fit all particles
  double xmin = 0, xmax = 1, ymin = 0, ymax = 1;  // view (when !view_auto): e.g. a zoom around the boom
  bool arrows = true;        // water velocity arrows on a regular grid
  int arrow_columns = 48;
  int arrow_phase = 0;       // phase whose velocity the arrows show
};

/// Draw one picture to a PNG file (atomically). Throws IoError if it cannot be written.
void render_png(const PictureInput& in, const PictureOptions& opt, const std::string& path);

/// Called by the runner at every output: draws the pictures the case asks for
/// (output.pictures times, output.picture_every) into DIR/pictures/.
void render_run_pictures(const std::string& dir, const Simulation& sim, long output_index,
                         std::vector<double>& pictures_done);

/// Called at the end of a run: animation (if asked), plots and report.html.
void finish_run_pictures(const std::string& dir, const Simulation& sim,
                         const std::vector<std::pair<double, std::string>>& snapshots);

// ---------------------------------------------------------------------------------------
// Additions: helpers the runner's three calls are built from, public for tests and tools.

/// An opaque sRGB colour.
struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Rgb&) const = default;
};

/// Colour of fluid phase `phase` given all phase names: a phase whose name contains "water"
/// is light blue; oils take orange ("light"), brown ("heavy"), black, vermillion, purple and
/// yellow tones (Okabe-Ito based, colour-blind friendly), in that order.
Rgb phase_colour(const std::vector<std::string>& phase_names, int phase, int carrier = -1);
Rgb wall_colour();  // kind 1: grey
Rgb body_colour();  // kind 2 (boom, flap): dark red

/// The index of the water phase among the names ("water" in the name; else 0).
int water_phase_index(const std::vector<std::string>& phase_names);

/// Size (width, height) in pixels of the picture render_png draws for these inputs.
/// It depends on the view, the options and the phase names only (so frames of one
/// animation share a size), never on the velocities.
std::pair<int, int> picture_size(const PictureInput& in, const PictureOptions& opt);

/// Draw one picture and return the PNG file's bytes.
std::string render_png_data(const PictureInput& in, const PictureOptions& opt);

/// The view box render_png uses when opt.view_auto: the particles' bounding box plus a margin.
std::array<double, 4> auto_view(const PictureInput& in);

/// The view of the case's output.zoom, [xmin, xmax, ymin, ymax] in metres (absolute
/// coordinates, e.g. the stretch of the flume the boom travels and the water surface).
/// Empty if no zoom is set.
std::vector<double> zoom_view(const Simulation& sim);

/// Draw a run's state from its snapshots after the run (`boomsph picture`): the first snapshot
/// of RUN_DIR/snapshots.pvd at or after `time` (s), with the case `c` of the run (phases,
/// spacing), `width` pixels wide, into `path` (atomically). `view`: [xmin, xmax, ymin, ymax] in
/// metres, or empty for the whole flume. Returns the snapshot's time. Throws IoError (no
/// snapshots, an unreadable one) or CaseError (no snapshot at or after `time`).
double render_snapshot_png(const Case& c, const std::string& run_dir, double time, const std::vector<double>& view,
                           int width, const std::string& path);

/// One picture that a run drew, as listed in DIR/pictures/index.json.
struct PictureRecord {
  std::string file;  // relative to the run folder, e.g. "pictures/pic_00012.png"
  double time = 0;
  long output = -1;  // output index, -1 if none
  bool zoom = false;
};
/// Read DIR/pictures/index.json (empty if absent or unreadable), sorted by time, full views first.
std::vector<PictureRecord> read_picture_index(const std::string& dir);

}  // namespace boomsph
