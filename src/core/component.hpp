#pragma once
// A component: something in the domain besides the fluid's own pair physics (a rigid body, an
// inlet, a porous zone). It takes part in a time step only through these hooks, which the
// integrators (integrators.hpp) call in a fixed sequence (docs/architecture.md lists it), so
// every component works with every scheme. A hook a component does not need is left empty.
#include <limits>

#include "core/archive.hpp"

namespace boomsph {

class System;

class Component {
public:
  virtual ~Component() = default;
  virtual const char* name() const = 0;

  /// After the pair forces of a state: add per-particle accelerations (a porous zone's drag)
  /// or gather the fluid's force on a body.
  virtual void forces(System&) {}
  /// Advance the velocities the component owns by dt (a free body's Newton's law).
  virtual void kick(System&, double /*dt*/) {}
  /// Advance the positions the component owns from the system's time t to t + dt (prescribed
  /// motion, a tow, placing a body's particles).
  virtual void drift(System&, double /*dt*/) {}
  /// Create or remove particles at the system's current time (an inlet).
  virtual void emit(System&) {}
  /// Impose velocities on fluid particles at the current time (an inlet holding its oil).
  virtual void constrain(System&) {}
  /// The largest speed the component imposes (enters the CFL condition), m/s.
  virtual double max_speed(const System&) const { return 0.0; }
  /// A time-step limit of the component's own (a stiff drag), s.
  virtual double dt_limit(const System&) const { return std::numeric_limits<double>::infinity(); }
  /// Checkpoint state: everything needed to continue bit for bit.
  virtual void save(ArchiveWriter&) const {}
  virtual void load(ArchiveReader&) {}
};

}  // namespace boomsph
