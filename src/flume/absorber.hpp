#pragma once
// The porous wave absorber (paper eqs. 24-26; docs/model.md §3.4): a drag on the fluid inside
// [x0, x1], u times (nu n_w / K_p + C_f n_w^2 |u| / sqrt(K_p)), weighted by the zone's profile.
#include "core/component.hpp"
#include "flume/case.hpp"

namespace boomsph {

class Absorber : public Component {
public:
  explicit Absorber(const AbsorberDef& def) : def_(def) {}
  const char* name() const override { return "absorber"; }
  /// Add the drag to the acceleration of every fluid particle inside the zone.
  void forces(System& S) override;
  /// The explicit drag is stable for dt < 1/(2 k), k its largest coefficient.
  double dt_limit(const System& S) const override;

private:
  AbsorberDef def_;
};

}  // namespace boomsph
