#pragma once
// Estimates of how long `boomsph paper` and `boomsph critical` will take, printed before they
// start, and the progress line with an ETA while their runs go. Both are estimates: the particle
// count and the step (the CFL limit) are known before a run, its speed is measured over a few
// steps, and a run that fails or goes unstable ends early.
#include <chrono>
#include <cstddef>
#include <string>
#include <vector>

namespace boomsph {

struct Case;

/// What a run will cost.
struct RunEstimate {
  double fluid_particles = 0;
  double simulated = 0;  // s: the simulated time it will run (an upper bound where a rising speed or failure ends it)
  double dt = 0;         // s: the step, from the CFL condition at the largest imposed speed
  bool at_most = false;  // it may end earlier (a rising speed: at the failure)
  double steps() const { return dt > 0 ? simulated / dt : 0.0; }
  double particle_steps() const { return fluid_particles * steps(); }
};

/// Builds the case's particles (nothing is stepped) and reads the simulated time off the case:
/// the tow's time to boom.x_end (capped at time.end), a rising speed's time to its speed_max or
/// the course's end, else time.end.
RunEstimate estimate_run(const Case& c);

/// Where a towed boom meets the oil, about: contact_distance before the far edge of every place
/// oil is put (inlet zone, initial slicks), plus half the float.
double tow_contact_x(const Case& c);

/// Fluid-particle steps per second of the case on `threads` OpenMP threads, measured over a few
/// steps after the first (the median of chunks of 5 steps over about 1.5 s); 0 when the case cannot
/// be stepped.
double measure_speed(const Case& c, int threads);

/// The simulated time of the last row of DIR/timeseries.csv (a stopped run's progress); 0 if none.
double run_simulated_time(const std::string& dir);

/// The wall time of the runs of a pool, estimated before it starts, and the words that say so.
struct PoolEstimate {
  std::vector<double> walls;  // s, a run: 0 for a run that is kept
  double total = 0;           // s, the pool's, `slots` at a time
  std::string detail;         // "8 run(s) of about 20400 fluid particles, ... steps/s"
  std::string words;          // "about 2 h 05 min (an estimate: <detail>)"
};

/// For runs of these cases (already finished ones, `kept`, cost nothing; a stopped one costs what
/// is left after `done_until` simulated seconds) run `slots` at a time with `threads` threads each,
/// at `speed` fluid-particle steps per second for one run alone.
PoolEstimate estimate_pool(const std::vector<RunEstimate>& runs, const std::vector<bool>& kept,
                           const std::vector<double>& done_until, int slots, int threads, double speed);

/// "45 s", "12 min", "2 h 05 min".
std::string duration_words(double seconds);

/// The slots' finishing time when runs of these wall times go `slots` at a time, each to the
/// least busy slot, longest first.
double makespan(std::vector<double> walls, int slots);

/// The progress of a pool of runs: reads each running run's simulated time from the last row of
/// its timeseries.csv and prints one line, rewritten in place on a terminal (every 2 s) and a
/// line every 5 minutes otherwise, with the ETA from the estimates corrected by the speed the
/// runs have shown so far.
class Progress {
public:
  struct Job {
    std::string name, dir;
    double simulated = 0;  // expected simulated end (s)
    double wall = 0;       // estimated wall seconds for the whole run
  };
  Progress(std::string what, std::vector<Job> jobs, int slots);
  /// Estimated wall seconds of runs that will come after these (the bisection's later rounds).
  void set_after(double wall) { after_ = wall; }
  void started(std::size_t i);
  void done(std::size_t i);
  /// Print if it is time to.
  void tick();
  /// Remove the line from the terminal (before other output, and at the end).
  static void clear_line();

private:
  struct State {
    bool running = false, finished = false;
    double t0 = 0, t = 0;  // simulated time when it started (a resumed run) and now
    std::chrono::steady_clock::time_point since;
    double wall = 0;       // wall seconds it has run
  };
  double simulated_now(const Job& j) const;
  std::string what_;
  std::vector<Job> jobs_;
  std::vector<State> st_;
  int slots_;
  double after_ = 0;
  bool tty_;
  std::chrono::steady_clock::time_point last_;
};

}  // namespace boomsph
