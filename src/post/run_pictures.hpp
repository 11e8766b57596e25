#pragma once
// What the run's pictures (run_pictures.cpp), its animation (animation.cpp) and its plots
// (plots.cpp) share. Internal to src/post: callers use post/render.hpp.
#include <array>
#include <string>
#include <utility>
#include <vector>

#include "post/render.hpp"

namespace boomsph {

struct Case;

namespace detail {

/// The legend's name for kind 2 particles: "boom", "flap", "boom, flap" or "moving body".
std::string body_label_of(const Case& c);

/// The simulation's particles as a picture's input.
PictureInput input_of(const Simulation& sim);

/// The options of a run's pictures: arrows for the carrier (the water).
PictureOptions base_options(const Case& c);

/// The options of a zoomed picture: base_options with the view fixed to `view`, [xmin, xmax,
/// ymin, ymax] in metres, and fewer arrow columns.
PictureOptions zoom_options(const Case& c, const std::vector<double>& view);

/// The options of an animation's frames (smaller pictures) with the view fixed.
PictureOptions frame_options(const Case& c, const std::array<double, 4>& view);

/// "boomsph: warning: could not write FILE: WHAT" on standard error.
void warn(const std::string& file, const std::string& what);

/// The animation from the run's snapshots (or, without snapshots, the frames drawn during the
/// run): DIR/animation.mp4 through ffmpeg, else DIR/animation.png (APNG). Adds what the report
/// should say to `notes`.
void make_animation(const std::string& dir, const Simulation& sim,
                    const std::vector<std::pair<double, std::string>>& snaps, std::vector<std::string>& notes);

/// The plots of the run's time series (scripts/plot_timeseries.py) into DIR/plots/. Adds what the
/// report should say to `notes`.
void make_plots(const std::string& dir, const Simulation& sim, std::vector<std::string>& notes);

}  // namespace detail
}  // namespace boomsph
