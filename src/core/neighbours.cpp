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
        if (KIND[a] != kFluid) {
          mid_[a] = start_[a];
          continue;
        }
        const double xa = X[a], ya = Y[a];
        solids.clear();
        const std::uint32_t c = g.cell_of[a];
        const int cx = g.column_of_cell(c), cy = g.row_of_cell(c);
        const std::uint32_t y0 = static_cast<std::uint32_t>(cy > 0 ? cy - 1 : 0);
        const std::uint32_t y1 = static_cast<std::uint32_t>(cy < g.ncy - 1 ? cy + 1 : g.ncy - 1);
        const auto ncy = static_cast<std::uint32_t>(g.ncy);
        // rows y0..y1 of column x: fluid neighbours when `forward` says so, solid ones always
        auto scan = [&](int x, auto forward) {
          const std::uint32_t base = static_cast<std::uint32_t>(x) * ncy;
          for (std::uint32_t b = g.cell_start[base + y0]; b < g.cell_start[base + y1 + 1]; ++b) {
            if (b == a) continue;
            const double rx = g.dx_image(xa - X[b]), ry = ya - Y[b];
            if (rx * rx + ry * ry >= r2max) continue;
            if (KIND[b] != kFluid) solids.push_back(b);
            else if (forward(b)) buf.push_back(b);
          }
        };
        const int prev = cx > 0 ? cx - 1 : g.periodic_x ? g.ncx - 1 : -1, next = g.next_column(cx);
        scan(cx, [&](std::uint32_t b) { return b > a; });  // in its own column, the later particles
        if (next >= 0 && next != cx) scan(next, [](std::uint32_t) { return true; });  // the next column
        if (prev >= 0 && prev != cx && prev != next) scan(prev, [](std::uint32_t) { return false; });  // its solids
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
