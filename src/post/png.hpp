#pragma once
// Animated PNG (APNG), for a run's animation where ffmpeg is not installed.
#include <string>
#include <vector>

namespace boomsph {

/// Assemble an animated PNG (APNG) from PNG files of equal size and colour type (as written
/// by render_png). Frames of another size are left out. Written atomically.
/// Returns the number of frames written; throws IoError if none can be.
int write_apng(const std::vector<std::string>& png_files, int fps, const std::string& path);

}  // namespace boomsph
