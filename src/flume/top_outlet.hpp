#pragma once
// The domain's open top ([domain] top = "open", the default; docs/case-format.md): a fluid particle
// thrown above the domain's top (spray off a wave striking the boom, a splash over the float) is
// taken out of the flume and counted, as DualSPHysics excludes the particles that leave its domain,
// instead of stopping the run. More than `max_out` of them stops it as unstable: then it is no
// longer spray. Oil taken out is kept in the oil account as escaped (OilTracker::account), the
// conservative reading.
#include <cstdint>
#include <vector>

#include "core/component.hpp"

namespace boomsph {

class TopOutlet : public Component {
public:
  /// carrier: the carrier phase (water); every other phase is oil. max_out: the most particles
  /// that may leave through the top before the run stops as unstable.
  TopOutlet(int carrier, std::vector<double> rho0, long max_out);
  const char* name() const override { return "open top"; }
  void emit(System& S) override;
  void save(ArchiveWriter& w) const override;
  void load(ArchiveReader& r) override;

  /// What has left through the top so far: particles of the carrier, of oil; oil mass and volume.
  long water_count() const { return water_; }
  long oil_count() const { return oil_; }
  double oil_mass() const { return oil_mass_; }
  double oil_volume() const { return oil_volume_; }
  /// The last particle to leave: its id, time (s), position and velocity (for the log).
  struct Exit {
    long id = -1;
    double t = 0, x = 0, y = 0, vx = 0, vy = 0;
    int phase = 0;
  };
  const Exit& last() const { return last_; }

private:
  int carrier_;
  std::vector<double> rho0_;
  long max_out_;
  long water_ = 0, oil_ = 0;
  double oil_mass_ = 0, oil_volume_ = 0;
  Exit last_;
  std::vector<std::uint8_t> drop_;
};

}  // namespace boomsph
