#pragma once
// The stepped-speed test (ASTM F2084; `boomsph critical --method stepped`, docs/critical-speed.md):
// one current-flume run whose target speed is a staircase (flume/speed_ramp.hpp); from its
// timeseries.csv rows, per step over the last part of its hold: the speed, the tow force on the
// boom, the net loss rate, the headwave's thickness, the oil still contained; then the first-loss
// and gross-loss speeds, and the chart a boom test report shows.
#include <limits>
#include <string>
#include <vector>

namespace boomsph {

/// The cumulative column of timeseries.csv (m^2 per metre) whose rise over a hold, divided by its
/// duration, is the step's net loss rate.
inline constexpr const char* kLossVolumeColumn = "oil_lost_volume";

/// The default hold of each step (s, --hold): long enough for the headwave to become steady
/// after a step: on cases/current/light.toml at dx = 0.094 the headwave (slick_head_thickness,
/// 1-s means) is steady from about 8 s after a step from 0.3 to 0.4 m/s, so the last half of a
/// 16-s hold is past the transient.
inline constexpr double kDefaultStepHold = 16.0;
/// The default step (m/s, --step): about 0.1 knot.
inline constexpr double kDefaultSpeedStep = 0.05;

/// The part of each step's hold its measures are reduced over: the last half.
inline constexpr double kStepReducedPart = 0.5;

/// The timeseries.csv fields the reduction reads, one row.
struct StepRow {
  double t = 0;
  double target = 0;     // current_target (m/s)
  double force = 0;      // boom_fx_mean: the boom's x-force averaged since the previous row (N/m)
  double lost = 0;       // kLossVolumeColumn (m^2 per metre)
  double head = std::numeric_limits<double>::quiet_NaN();  // slick_head_thickness (m)
  double face = std::numeric_limits<double>::quiet_NaN();  // slick_face_thickness (m)
  double contained = 0;  // oil_contained (m^2 per metre)
  /// oil_lost_<mode>: the volume lost by each mode so far (FailureMode's order), when the series has them
  std::vector<double> lost_by_mode;
  /// the case's gauges ([[gauges]]: the columns between t and step), in the header's order
  std::vector<double> gauges;
};

/// The rows of a run's timeseries.csv (its text); with `gauge_names`, the names of its gauge
/// columns (StepRow::gauges) go there. Throws IoError naming `what` (the file) and the column when
/// a column it needs is missing, or a row cannot be read.
std::vector<StepRow> read_step_rows(const std::string& csv_text, const std::string& what,
                                    std::vector<std::string>* gauge_names = nullptr);

/// One step of the staircase, reduced.
struct StepResult {
  double speed = 0;            // the step's target speed (m/s)
  double t_start = 0, t_end = 0;  // its first and last row's times (s)
  double window_start = 0;     // the first row of the part it is reduced over (s)
  bool complete = false;       // the run held it for its whole hold
  double tow_force = std::numeric_limits<double>::quiet_NaN();       // N/m: mean boom_fx_mean
  double loss_rate = std::numeric_limits<double>::quiet_NaN();       // m^2/s: the lost volume's rise / duration
  double head_thickness = std::numeric_limits<double>::quiet_NaN();  // m: mean (finite rows)
  double face_thickness = std::numeric_limits<double>::quiet_NaN();  // m: mean (finite rows)
  double contained_volume = std::numeric_limits<double>::quiet_NaN();  // m^2 per metre at the step's last row
  /// The modes of the step's loss: those holding at least 10% of the volume lost by mode over the
  /// part reduced over (oil_lost_<mode>), largest first; none without loss.
  std::vector<std::string> modes;
  /// each gauge's mean over the part reduced over (finite rows; StepRow::gauges' order)
  std::vector<double> gauges;
};

/// The steps of a staircase from the run's rows: each speed in `speeds` (ascending) is the rows
/// whose target is that speed (within 1e-9 m/s); a step is reduced over its rows in the last
/// `part` (0 < part <= 1) of the hold, [t_end - part * hold, t_end]. A speed with no rows (the
/// run ended before it) gives no step; a step whose rows span less than the hold (less one and a
/// half of their spacing) is not complete: the run left it early.
std::vector<StepResult> reduce_steps(const std::vector<StepRow>& rows, const std::vector<double>& speeds, double hold,
                                     double part);

/// The index of the first complete step whose loss rate is at least `rate`; -1 if none.
int first_step_at_loss(const std::vector<StepResult>& steps, double rate);

/// The chart of a stepped test: the net loss rate (with the first-loss and gross-loss rates) and
/// the tow force against the speed, one point a step. Throws IoError if it cannot be written.
void write_stepped_png(const std::vector<StepResult>& steps, double first_loss_rate, double gross_loss_rate,
                       const std::string& title, const std::string& path);

}  // namespace boomsph
