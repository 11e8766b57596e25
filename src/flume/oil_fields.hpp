#pragma once
// Oil as fields on a measurement grid in metres (docs/model.md §4.7): the oil volume fraction
// interpolated by SPH with Shepard normalisation on square cells of side measure.cell, the
// slick's thickness profile h(x) from it, and the headwave's and the face's measures from h(x).
// Computed once per output; nothing here writes files.
#include <cstddef>
#include <limits>
#include <vector>

#include "core/kernel.hpp"
#include "core/particles.hpp"

namespace boomsph {

class Simulation;

/// The oil volume fraction alpha on the cells of a band: column i, row j has its centre at
/// (x0 + (i + 1/2) cell, y0 + (j + 1/2) cell).
struct OilField {
  double x0 = 0, y0 = 0, cell = 0.01;
  int nx = 0, ny = 0;
  std::vector<double> alpha;  // alpha[i * ny + j]

  double xc(int i) const { return x0 + (i + 0.5) * cell; }
  double yc(int j) const { return y0 + (j + 0.5) * cell; }
  double at(int i, int j) const {
    return alpha[static_cast<std::size_t>(i) * static_cast<std::size_t>(ny) + static_cast<std::size_t>(j)];
  }
  /// h(x) of each column: the integral of alpha over y (m), alpha summed times cell.
  std::vector<double> thickness() const;
  /// The oil volume (m^2 per metre) in the cells whose centre lies below y.
  double volume_below(double y) const;
};

/// alpha(x) = sum_j V_j W(x - x_j) [j oil] / sum_j V_j W(x - x_j) [j fluid], V_j = m_j / rho_j,
/// with the kernel K, at the cell centres covering [xlo, xhi] x [ylo, yhi]; the fluid particles
/// are those of kind Fluid, the oil those of a phase other than `carrier`. Where the fluid's
/// kernel sum (the denominator) is below 1/2 the point is outside the fluid (above its free
/// surface, or against a wall or body) and alpha is 0 there.
OilField oil_fraction_field(const Particles& P, int carrier, const Kernel& K, double cell, double xlo, double xhi,
                            double ylo, double yhi);

/// The slick's measures (docs/model.md §4.7); NaN where there is no slick in front of the boom.
struct SlickMeasures {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double head_thickness = kNaN;  // slick_head_thickness (m)
  double head_x = kNaN;          // slick_head_x: the nose (m)
  double length = kNaN;          // slick_length: nose to the boom's face (m)
  double face_thickness = kNaN;  // slick_face_thickness (m)
  double below_tip = 0;          // oil_below_tip (m^2 per metre)
  bool head_resolved = false;    // slick_head_resolved: head_thickness >= the kernel's support 2h
};

/// The length behind the nose over which the head's thickness is the largest h (m), at most
/// half the slick's length.
constexpr double kHeadWindow = 0.5;

/// The measures from a field whose columns run from upstream (small x) to the boom, the boom's
/// face at x_face and its skirt's tip at y_tip: the nose is the first column from upstream with
/// h > nose_threshold; the head thickness the largest h over the columns whose centres lie in
/// [nose, nose + min(kHeadWindow, length / 2)]; the face thickness the largest h over the columns
/// whose centres lie within the kernel's support (2h, `support`) in front of the face; oil below
/// the tip is the field's oil volume below y_tip.
SlickMeasures measure_slick(const OilField& f, double x_face, double y_tip, double nose_threshold, double support);

/// The measures of a flume's slick now: the field over the oil not behind the boom's trailing
/// edge (the oil account's contained side), on cells of measure.cell over the band that oil
/// occupies widened by the kernel's support, from the band's upstream end to the trailing edge;
/// the nose threshold is one particle spacing dx. All NaN (below_tip 0) without a boom or oil.
SlickMeasures slick_measures(const Simulation& sim);

}  // namespace boomsph
