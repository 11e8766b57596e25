#include "core/neighbours.hpp"

namespace boomsph {

namespace {
constexpr std::uint8_t kFluid = static_cast<std::uint8_t>(Kind::Fluid);
}

void NeighbourList::build(const CellGrid& g, const Particles& P, const double* X, const double* Y, double radius) {
  const std::size_t n = P.size();
  const std::size_t nb = (n + kBlock - 1) / kBlock;
  if (blocks_.size() < nb) blocks_.resize(nb);
  start_.resize(n);
  mid_.resize(n);
  const double r2max = radius * radius;
  const std::uint8_t* KIND = P.kind.data();
#pragma omp parallel
  {
    std::vector<std::uint32_t> solids, buf;
#pragma omp for schedule(dynamic, 1)
    for (std::size_t k = 0; k < nb; ++k) {
      buf.clear();
      const std::size_t a1 = std::min(n, (k + 1) * kBlock);
      for (std::size_t a = k * kBlock; a < a1; ++a) {
        start_[a] = static_cast<std::uint32_t>(buf.size());
        const bool fluid = KIND[a] == kFluid;
        const double xa = X[a], ya = Y[a];
        solids.clear();
        for_each_candidate(g, g.cell_of[a], [&](std::uint32_t b) {
          if (b == a) return;
          const double rx = g.dx_image(xa - X[b]), ry = ya - Y[b];
          if (rx * rx + ry * ry >= r2max) return;
          if (KIND[b] == kFluid) buf.push_back(b);
          else if (fluid) solids.push_back(b);
        });
        mid_[a] = static_cast<std::uint32_t>(buf.size());
        buf.insert(buf.end(), solids.begin(), solids.end());
      }
      // copied into a block of its own size (a growing vector would hold up to twice that)
      std::vector<std::uint32_t>& blk = blocks_[k];
      if (blk.capacity() < buf.size() || blk.capacity() > buf.size() + buf.size() / 4) {
        std::vector<std::uint32_t>().swap(blk);
        blk.reserve(buf.size() + buf.size() / 16);
      }
      blk.assign(buf.begin(), buf.end());
    }
  }
}

std::size_t NeighbourList::entries() const {
  std::size_t s = 0;
  for (const auto& b : blocks_) s += b.size();
  return s;
}

std::size_t NeighbourList::bytes() const {
  std::size_t s = (start_.capacity() + mid_.capacity()) * 4;
  for (const auto& b : blocks_) s += b.capacity() * 4;
  return s;
}

}  // namespace boomsph
