#pragma once
// The oil inlet (docs/model.md §3.3): rows of oil particles created just above the still-water
// surface across the inlet's width, moving down at the inlet speed for the inlet's duration;
// the oil inside the zone is held at that velocity until the inlet stops.
#include "core/component.hpp"
#include "flume/case.hpp"

namespace boomsph {

class Inlet : public Component {
public:
  /// still_level: the still-water surface, or the top of the fluid under the inlet where that is
  /// higher (the zone starts half a spacing above it unless def.y is set); rho: the oil's rest
  /// density.
  Inlet(const InletDef& def, double dx, double still_level, double rho);
  const char* name() const override { return "inlet"; }
  void emit(System& S) override;
  void constrain(System& S) override;
  void save(ArchiveWriter& w) const override;
  void load(ArchiveReader& r) override;

  /// Oil created so far (mass, kg per metre) and what the inlet creates in all (released() falls
  /// short only by what rows too crowded to carry it still owe).
  double released() const { return released_; }
  double planned() const { return planned_; }

private:
  InletDef def_;
  double dx_, still_level_, rho_;
  double released_ = 0, planned_ = 0;
  double row_y_ = -1e300;  // height of the newest row (-1e300: none yet)
  double owed_ = 0;        // mass of skipped slots not yet carried by the particles made since
};

}  // namespace boomsph
