#pragma once
// checkpoint.bin: everything a stopped run needs to continue bit for bit. The file holds a
// header, the simulation's state (system and components, written by the components
// themselves), the oil account and the run's output bookkeeping; it is written atomically.
#include <string>
#include <utility>
#include <vector>

namespace boomsph {

class Simulation;
class OilTracker;

/// The output bookkeeping of a run (what has been written so far).
struct RunState {
  double next_output = 0;
  long output_index = 0;
  std::vector<std::pair<double, std::string>> pvd;
  std::vector<std::string> csv_rows;
  double wall_before = 0;  // wall seconds of earlier segments (resume)
  long steps_before = 0;
  std::vector<double> pictures_done;
};

/// Write DIR/checkpoint.bin. Throws IoError.
void write_checkpoint(const std::string& dir, const Simulation& sim, const OilTracker& oil, const RunState& st,
                      double wall_now);

/// Read DIR/checkpoint.bin into a simulation built from the run's case, and the rows of
/// DIR/timeseries.csv written when it was taken. Throws IoError naming the file.
void read_checkpoint(const std::string& dir, Simulation& sim, OilTracker& oil, RunState& st);

}  // namespace boomsph
