#pragma once
// The flap wave maker (paper §3.1): a plate hinged on the flume bottom at the left end, rotated
// by a prescribed angle theta(t) = -A sin(2 pi t / T) (docs/model.md §3.2).
#include "core/rigid_body.hpp"
#include "flume/case.hpp"

namespace boomsph {

struct Particles;

class Flap : public RigidBody {
public:
  Flap(int index, const WaveMakerDef& def);
  /// Append the flap's particles (kind Body, body-frame coordinates in lx, ly): `layers` columns
  /// of dx behind the hinge's vertical, from the hinge up to its height.
  void add_particles(Particles& P, double dx, double rho_wall) const;
  /// theta and omega at t + dt; the particles placed there.
  void drift(System& S, double dt) override;
  /// The angle and angular velocity at time t.
  static void motion(const WaveMakerDef& w, double t, double& theta, double& omega);

private:
  WaveMakerDef def_;
};

}  // namespace boomsph
