#pragma once
// Where fluid leaves the flume as spray (docs/case-format.md, [domain] top and [wavemaker] back):
// a fluid particle thrown above the domain's top (spray off a wave striking the boom, a splash over
// the float), or over the wave maker's flap to behind it, is taken out of the run and counted, as
// DualSPHysics excludes the particles that leave its domain, instead of stopping the run (or
// falling through the floor behind the flap). More than `max_out` of them in all stops the run as
// unstable: then it is no longer spray. Oil taken out is kept in the oil account as escaped
// (OilTracker::account), the conservative reading.
#include <cstdint>
#include <vector>

#include "core/component.hpp"

namespace boomsph {

class Flap;

class SprayOutlet : public Component {
public:
  /// top: take out fluid above the domain's top. flap (null: none): take out fluid more than half a
  /// spacing behind the flap's back face, the flap being `layers` particles of dx thick and `height`
  /// long: below its top, or above it moving away from the flume (above it and moving back, it may
  /// still land in front).
  /// carrier: the carrier phase (water); every other phase is oil. max_out: the most particles that
  /// may leave in all before the run stops as unstable.
  SprayOutlet(bool top, const Flap* flap, int layers, double height, double dx, int carrier, std::vector<double> rho0,
              long max_out);
  const char* name() const override { return "spray outlet"; }
  void emit(System& S) override;
  void save(ArchiveWriter& w) const override;
  void load(ArchiveReader& r) override;

  /// What has left through one way out so far: particles of the carrier and of oil; oil volume
  /// (m^2 per metre) and mass (kg per metre).
  struct Count {
    long water = 0, oil = 0;
    double oil_volume = 0, oil_mass = 0;
  };
  enum Way { kTop = 0, kBehindFlap = 1 };
  const Count& count(Way w) const { return counts_[w]; }
  long total() const { return counts_[0].water + counts_[0].oil + counts_[1].water + counts_[1].oil; }
  double oil_volume() const { return counts_[0].oil_volume + counts_[1].oil_volume; }
  double oil_mass() const { return counts_[0].oil_mass + counts_[1].oil_mass; }
  bool top() const { return top_; }
  bool behind_flap() const { return flap_ != nullptr; }
  /// The most particles that may leave in all before the run stops as unstable.
  long max_out() const { return max_out_; }
  /// The last particle to leave: its id, time (s), position, velocity and way out (for the log).
  struct Exit {
    long id = -1;
    double t = 0, x = 0, y = 0, vx = 0, vy = 0;
    int phase = 0, way = 0;
  };
  const Exit& last() const { return last_; }

private:
  bool top_;
  const Flap* flap_;
  double back_;  // the flap's back face less half a spacing, in its own frame (negative)
  double height_;
  int carrier_;
  std::vector<double> rho0_;
  long max_out_;
  Count counts_[2];
  Exit last_;
  std::vector<std::uint8_t> drop_;
};

}  // namespace boomsph
