#pragma once
// A rigid body made of particles (kind Body): its pose and velocity, the fluid's force on it
// (eq. 22, summed from the reactions (21) of its particles) and the placing of its particles
// from its pose. How it moves is its subclass's: a prescribed motion (flume/flap.hpp) or a
// towed body free to heave (flume/boom.hpp).
#include <string>

#include "core/component.hpp"
#include "core/vec.hpp"

namespace boomsph {

class RigidBody : public Component {
public:
  RigidBody(int index, std::string label) : index_(index), label_(std::move(label)) {}
  const char* name() const override { return label_.c_str(); }
  /// The body index its particles carry (Particles::body).
  int index() const { return index_; }

  // pose: reference point (hinge or centre of mass) and angle; velocity; mass properties
  double xc = 0, yc = 0, theta = 0;
  double vx = 0, vy = 0, omega = 0;
  double mass = 0, inertia = 0;
  double fx = 0, fy = 0, torque = 0;  // fluid force on the body, eq. (22)
  // acceleration of its reference point (m/s^2) and angular acceleration (1/s^2), as its motion
  // last set them: the pressure its particles carry for the fluid is that of g - a (wall_pressures)
  double acc_x = 0, acc_y = 0, acc_theta = 0;
  /// The acceleration of the body's point at (x, y): a + alpha x r - omega^2 r, r from (xc, yc).
  Vec2 acceleration_at(double x, double y) const {
    const double rx = x - xc, ry = y - yc;
    return {acc_x - acc_theta * ry - omega * omega * rx, acc_y + acc_theta * rx - omega * omega * ry};
  }
  std::size_t particles = 0;

  /// Place its particles (position and velocity) from the pose: x = xc + R(theta) l,
  /// v = (vx, vy) + omega x (x - xc).
  void place_particles(System& S) const;
  /// Store the pose and velocity, and the force it was last given.
  void save(ArchiveWriter& w) const override;
  void load(ArchiveReader& r) override;
  double max_speed(const System&) const override;

private:
  int index_;
  std::string label_;
};

}  // namespace boomsph
