#pragma once
// Variable resolution (docs/model.md §2.7): the roles of the fluid particles at fixed [[refine]]
// boxes follow where the particles are. Each step, after the first half drift, a fine particle
// that has left the box turns passive and a passive one that has come in turns active (the
// coarse ones the other way round), and a particle past its passive layer is taken out
// (core/refine.hpp assign_roles). The counts of the run are in summary.json
// (`refine_activated`, `refine_deactivated`, `refine_removed`, `refine_removed_mass`).
#include <vector>

#include "core/component.hpp"
#include "core/refine.hpp"

namespace boomsph {

class RefineRoles : public Component {
public:
  /// h, dx: the coarse spacing's smoothing length and spacing.
  RefineRoles(std::vector<RefineBox> boxes, double h, double dx);
  const char* name() const override { return "refine roles"; }
  void emit(System& S) override;
  void save(ArchiveWriter& w) const override;
  void load(ArchiveReader& r) override;

  /// What the run has changed so far.
  const RoleChanges& total() const { return total_; }

private:
  std::vector<RefineBox> boxes_;
  double h_, dx_;
  RoleChanges total_;
  std::vector<std::uint8_t> drop_;
};

}  // namespace boomsph
