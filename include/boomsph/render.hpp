#pragma once
// Pictures of a run (PNG through Cairo), drawn by the program itself.
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace boomsph {

class Simulation;

/// What to draw: particle arrays (not owned) and how.
struct PictureInput {
  const std::vector<double>* x = nullptr;
  const std::vector<double>* y = nullptr;
  const std::vector<double>* vx = nullptr;
  const std::vector<double>* vy = nullptr;
  const std::vector<std::int16_t>* phase = nullptr;  // fluid phase index, -1 for solids
  const std::vector<std::uint8_t>* kind = nullptr;   // 0 fluid, 1 wall, 2 body
  std::vector<std::string> phase_names;
  double dx = 0.01;     // particle spacing (dot size)
  double h = 0.013;     // smoothing length (velocity interpolation radius)
  double time = 0;
  std::string title;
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

}  // namespace boomsph
