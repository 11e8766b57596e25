#include "flume/refine_roles.hpp"

#include <utility>

#include "core/archive.hpp"
#include "core/system.hpp"

namespace boomsph {

RefineRoles::RefineRoles(std::vector<RefineBox> boxes, double h, double dx) : boxes_(std::move(boxes)), h_(h), dx_(dx) {}

void RefineRoles::emit(System& S) {
  const RoleChanges c = assign_roles(S.P, boxes_, h_, dx_, drop_);
  total_ += c;
  if (c.removed > 0) {
    S.P.remove_if(drop_);
    // the particles after the first removed one have moved: the lists are stale (as SprayOutlet)
    S.grid.cell_of.clear();
  }
}

void RefineRoles::save(ArchiveWriter& w) const {
  w.pod(total_.activated), w.pod(total_.deactivated), w.pod(total_.removed), w.pod(total_.removed_mass);
}

void RefineRoles::load(ArchiveReader& r) {
  total_.activated = r.pod<long>(), total_.deactivated = r.pod<long>(), total_.removed = r.pod<long>();
  total_.removed_mass = r.pod<double>();
}

}  // namespace boomsph
