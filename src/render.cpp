// Placeholder until the picture module lands: draws nothing.
#include "boomsph/render.hpp"

namespace boomsph {
void render_png(const PictureInput&, const PictureOptions&, const std::string&) {}
void render_run_pictures(const std::string&, const Simulation&, long, std::vector<double>&) {}
void finish_run_pictures(const std::string&, const Simulation&, const std::vector<std::pair<double, std::string>>&) {}
}  // namespace boomsph
