#pragma once
// A case made runnable: the particles of its regions, walls, flume, flap and boom, placed and
// given their initial density; the core System over them; and the components the case asks for
// (flap, boom, inlet, absorber, current, oil sink). Everything after construction is the System's
// step, and the start of a rising speed once the oil meets the boom (step()).
#include <memory>
#include <string>
#include <vector>

#include "core/archive.hpp"
#include "core/system.hpp"
#include "flume/case.hpp"

namespace boomsph {

class Boom;
class Current;
class Flap;
class Inlet;
class OilSink;
class RefineRoles;
class SprayOutlet;

class Simulation {
public:
  /// Build a case's particles and components. Throws CaseError naming the file and key when the
  /// geometry does not make a runnable system.
  explicit Simulation(const Case& c);

  /// Advance one time step, no longer than dt_cap (if > 0). A tow speed or current that rises
  /// once the boom has met the oil starts to rise at the end of the first step where it has
  /// (oil_meets_boom, flume/oil.hpp). Throws InstabilityError when the run goes unstable.
  void step(double dt_cap = 0);

  const Case& config() const { return case_; }
  System& system() { return *sys_; }
  const System& system() const { return *sys_; }
  Particles& particles() { return sys_->P; }
  const Particles& particles() const { return sys_->P; }
  const CellGrid& grid() const { return sys_->grid; }
  const NeighbourList& neighbours() const { return sys_->nlist; }
  const Kernel& kernel() const { return sys_->K; }
  double time() const { return sys_->t; }
  long steps() const { return sys_->steps; }
  double dt() const { return sys_->dt; }
  double sound_speed() const { return sys_->c0; }
  /// The still-water level (the flume's depth, or just above the highest fluid particle).
  double still_level() const { return still_level_; }
  std::size_t fluid_count() const { return sys_->fluid_count(); }
  long pairs_last_step() const { return sys_->pairs; }
  const StepTimes& times() const { return sys_->times; }
  StepTimes& times() { return sys_->times; }
  long list_builds() const { return sys_->list_builds; }
  std::size_t bytes() const { return sys_->bytes(); }
  /// Oil created so far by the inlet (mass, kg per metre) and what it will create in all.
  double inlet_mass_released() const;
  double inlet_mass_planned() const;
  double initial_phase_mass(int phase) const { return sys_->initial_phase_mass[static_cast<std::size_t>(phase)]; }
  const std::vector<double>& rho0() const { return sys_->rho0; }
  const std::vector<double>& mu() const { return sys_->mu; }
  /// The towed boom and the flap, or nullptr where the case has none.
  const Boom* boom() const { return boom_; }
  Boom* boom() { return boom_; }
  const Flap* flap() const { return flap_; }
  /// The current's controller and its oil sink ([current]), or nullptr.
  const Current* current() const { return current_; }
  const OilSink* sink() const { return sink_; }
  /// What left as spray through the domain's open top (domain.top) and over the wave maker
  /// (wavemaker.back); null when both are closed.
  const SprayOutlet* spray_outlet() const { return spray_; }
  /// The role changes at the [[refine]] boxes (null without a box).
  const RefineRoles* refine_roles() const { return refine_roles_; }
  /// Oil taken out by the sink so far: mass (kg per metre) and volume (m^2 per metre).
  double oil_removed_mass() const;
  double oil_removed_volume() const;

  /// The boom has met the oil at time t: a tow speed (boom.speed_ramp) or a current's target
  /// (current.speed_ramp) that rises starts to rise then. Later calls change nothing. step()
  /// calls it when the oil first meets the boom.
  void begin_speed_rise(double t);
  /// A speed that rises (boom.speed_ramp, current.speed_ramp) has not started to rise yet.
  bool speed_rise_pending() const;
  /// The speed of the water past the boom that the case imposes at time t (m/s): the tow speed
  /// plus the current's target speed.
  double imposed_speed(double t) const;
  /// A rising tow speed or current has reached its speed_max: the run ends.
  bool speed_max_reached() const;

  /// The whole state, components included, for a checkpoint; load continues bit for bit.
  void save(ArchiveWriter& w) const;
  /// Throws ArchiveError when the data is short or does not fit the case.
  void load(ArchiveReader& r);

private:
  Case case_;
  std::unique_ptr<System> sys_;
  double still_level_ = 0;
  Boom* boom_ = nullptr;
  Flap* flap_ = nullptr;
  Inlet* inlet_ = nullptr;
  Current* current_ = nullptr;
  OilSink* sink_ = nullptr;
  SprayOutlet* spray_ = nullptr;
  RefineRoles* refine_roles_ = nullptr;
  double oil_x_source_min_ = 0;  // oil_source_x_min of the case, for the contact test in step()
};

}  // namespace boomsph
