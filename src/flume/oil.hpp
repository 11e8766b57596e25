#pragma once
// Oil accounting and boom failure (docs/model.md §4): where the oil is relative to the boom,
// and how the oil that escaped got past it.
#include <array>
#include <limits>
#include <string>
#include <vector>

#include "core/archive.hpp"
#include "flume/boom.hpp"
#include "flume/oil_loss.hpp"
#include "flume/simulation.hpp"
#include "flume/verdict.hpp"

namespace boomsph {

enum class FailureMode { Entrainment = 0, Drainage, CriticalAccumulation, SplashOver, Planing };
constexpr int kFailureModes = 5;
const char* failure_mode_name(FailureMode m);

/// Planing under the loss-rate rule: the skirt's tip has risen above its design depth by more
/// than this fraction of the design draft (docs/model.md §4.8).
constexpr double kPlaningTolerance = 0.25;
/// Under the loss-rate rule the state of the oil at the boom (what the oil that passes under the
/// skirt is lost by) is read from its volume-fraction field at most this often while oil passes
/// (s of simulated time).
constexpr double kModeInterval = 0.05;

/// The loss mode of oil passing under the skirt, from the state of the oil at the boom
/// (docs/model.md §4.8), in this order: planing (the tip's depth below the still waterline,
/// tip_depth, is less than (1 - kPlaningTolerance) of the design draft); critical accumulation
/// (face_thickness, the slick's thickness at the face, reaches tip_depth); drainage (a
/// continuous oil layer, volume fraction >= 0.5, runs from the face down to the tip:
/// layer_reaches_tip); entrainment otherwise (the oil that leaves is detached from the slick).
FailureMode under_loss_mode(double tip_depth, double design_draft, double face_thickness, bool layer_reaches_tip);

struct OilField;
/// A continuous oil layer runs down the boom's face to its tip in the field f: the cells with
/// alpha >= 0.5 connected (side to side) to the slick at the face (in each column within
/// `support` in front of the face x_face, the topmost run of such cells) reach down to
/// y_tip + support (the kernel resolves nothing closer to the skirt).
bool oil_layer_reaches_tip(const OilField& f, double x_face, double y_tip, double support);

/// Where the loss modes are read (m): the float's face, the boom's trailing edge, the skirt tip's
/// height, the still waterline and the design draft (the tip's depth at rest).
struct BoomSection {
  double x_face, x_trail, y_tip, waterline, design_draft;
};

/// The mode of the oil that passes under the skirt now (under_loss_mode): from the oil's
/// fraction field (oil_fraction_field, cells of `cell`) over the band from two kernel supports in
/// front of the face to the trailing edge, from a support below the tip to a support above the
/// highest oil there; the face thickness as measure_slick reads it (nose threshold dx).
FailureMode under_loss_state(const Particles& P, int carrier, const Kernel& K, double cell, double dx,
                             const BoomSection& b);

/// The towed boom has reached boom.x_end (the run ends there); false for a boom that is not towed.
bool boom_reached_end(const Simulation& sim);

/// The boom moves along the flume (boom.speed not 0, or a tow speed that rises).
bool boom_is_towed(const Case& c);

class OilTracker;
/// The run ends before time.end: the boom reached boom.x_end, it sank to the flume bottom, a
/// rising speed reached its speed_max, or it failed with failure.end_run.
bool run_is_over(const Simulation& sim, const OilTracker& oil);

/// The boom has met the oil (the forgiven transient starts there), for an oil particle at x_oil
/// that has not passed the boom's trailing edge: it is within contact_distance of the float's
/// face x_face (or under the float), or the face has passed x_source_min, the left edge of every
/// place oil was put (inlet zone, initial slicks): a slick the boom pushes ahead of it without
/// touching is being held.
bool boom_meets_oil(double x_face, double x_oil, double contact_distance, double x_source_min);

/// Left edge of the places case c puts oil (inlet zone, initial slicks); +inf without any.
double oil_source_x_min(const Case& c);

/// The boom meets the oil now: boom_meets_oil holds for some oil particle that has not passed the
/// boom's trailing edge, x_source_min being oil_source_x_min of the case. False where there is no
/// boom or no carrier phase. The oil account's contact time (OilTracker::t_contact) and the start
/// of a rising speed (Simulation::step) are the first step's end where it holds.
bool oil_meets_boom(const Simulation& sim, double x_source_min);

struct OilAccount {
  double released = 0;      // oil volume (m^2 per metre) created so far, initial slicks included
  double not_released = 0;  // still to come from the inlet
  double contained = 0;     // in front of the boom (the side it moves toward)
  double escaped = 0;       // behind the boom
  double escaped_fraction = 0;
  double mass_error = 0;    // |oil mass now - (initial + created)| / (initial + created)
  double lost = 0;          // net volume across the boom's trailing plane since the start (LossMeter)
};

class OilTracker {
public:
  explicit OilTracker(const Simulation& sim);
  /// Call after every step: records first crossings and classifies them.
  void update(const Simulation& sim);
  OilAccount account(const Simulation& sim) const;

  bool active() const { return active_; }
  double transient_end() const { return t_contact_ < 0 ? -1 : t_contact_ + transient_; }
  double escaped_after_transient() const { return escaped_late_; }
  const std::array<double, kFailureModes>& mode_volume() const { return mode_volume_; }
  double t_contact() const { return t_contact_; }
  /// Left edge of the places oil is put (inlet zone, initial slicks); +inf without any.
  double x_source_min() const { return x_source_min_; }
  /// The failure time by the case's rule: the first loss (loss_rate) or the escaped fraction's
  /// crossing (escaped_fraction), or the submergence if earlier; -1 while it has not failed.
  double failure_time() const { return failure_time(rule_); }
  /// The same by a given rule (summary.json's `verdicts` gives both).
  double failure_time(FailureDef::Rule rule) const;
  double escaped_early() const { return escaped_early_; }
  /// Modes that account for at least 10% of the classified lost oil (by the case's rule: the
  /// loss-mode volumes, or the crossings' modes), largest first, after "submergence".
  std::vector<std::string> modes() const { return modes(rule_); }
  std::vector<std::string> modes(FailureDef::Rule rule) const;
  bool failed() const { return failure_time() >= 0; }
  /// The case's rule: failure.rule.
  FailureDef::Rule rule() const { return rule_; }
  /// The net loss across the boom's trailing plane (m^2 per metre) and its mean rate over
  /// failure.window (m^2/s), under the float and over it.
  const LossMeter& loss() const { return loss_; }
  /// When the loss-rate rule's first loss and gross loss held (-1: not yet); the largest windowed
  /// net loss rate since the boom met the oil.
  double first_loss_time() const { return first_loss_.time(); }
  double gross_loss_time() const { return gross_loss_.time(); }
  double max_loss_rate() const { return max_loss_rate_; }
  /// The volume lost under and over the boom since it met the oil, by the mode of the loss
  /// (under_loss_mode; splash-over for oil over the float): positive flux only.
  const std::array<double, kFailureModes>& loss_mode_volume() const { return loss_mode_volume_; }
  /// The verdict as the run stands now: failed (when, how), held, or no verdict (the oil never
  /// reached the boom), with the escaped fractions and whether the tow is complete. The run's last
  /// lines, summary.json and report.html all say this one (flume/verdict.hpp words it).
  Verdict verdict(const Simulation& sim) const { return verdict(sim, rule_); }
  /// The verdict by a given rule, as if the case had chosen it.
  Verdict verdict(const Simulation& sim, FailureDef::Rule rule) const;
  /// Failure by submergence: the boom's top stayed more than failure.submergence below the
  /// still waterline for failure.submergence_time (from the time it went under), or the boom
  /// sank to the flume bottom.
  bool submerged() const { return submerged_time_ >= 0; }
  double submerged_time() const { return submerged_time_; }
  /// The boom's lowest point came within two particle spacings of the flume bottom: the run ends
  /// (nothing holds a boom up there; it would be pushed through the bottom).
  bool boom_lost() const { return boom_lost_; }

  /// The account's state, for a checkpoint.
  void save(ArchiveWriter& w) const;
  void load(ArchiveReader& r);

private:
  void update_loss(const Simulation& sim, double dt);
  FailureMode under_loss_state(const Simulation& sim) const;

  std::vector<std::uint8_t> crossed;  // by particle id
  std::array<double, kFailureModes> mode_volume_{};
  double escaped_late_ = 0, t_contact_ = -1, escape_time_ = -1;  // escape_time_: the fraction rule's
  double escaped_early_ = 0;  // crossed before the end of the initial transient
  double submerged_time_ = -1;
  double under_since_ = -1;  // the boom's top has been below the submergence depth since then
  bool boom_lost_ = false;
  bool active_ = false;
  double transient_ = 2.0;
  double threshold_ = 0.05;
  int carrier_ = 0;
  double initial_oil_mass_ = 0;
  double x_source_min_ = std::numeric_limits<double>::infinity();
  FailureDef::Rule rule_ = FailureDef::Rule::LossRate;
  LossMeter loss_;
  RateAbove first_loss_, gross_loss_;
  double max_loss_rate_ = 0;
  double t_last_ = 0;  // the time of the last update
  std::array<double, kFailureModes> loss_mode_volume_{};
  FailureMode under_state_ = FailureMode::Entrainment;
  double under_state_time_ = -1;  // when under_state_ was read from the field
};

}  // namespace boomsph
