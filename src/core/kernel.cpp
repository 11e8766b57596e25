#include "core/kernel.hpp"

#include <stdexcept>

namespace boomsph {

KernelType kernel_from_name(std::string_view n) {
  if (n == "new_cubic" || n == "new-cubic") return KernelType::NewCubic;
  if (n == "cubic_spline" || n == "cubic-spline") return KernelType::CubicSpline;
  if (n == "wendland" || n == "wendland_c2") return KernelType::Wendland;
  throw std::invalid_argument("unknown kernel");
}

std::string kernel_name(KernelType t) {
  switch (t) {
    case KernelType::NewCubic: return "new_cubic";
    case KernelType::CubicSpline: return "cubic_spline";
    case KernelType::Wendland: return "wendland";
  }
  return "?";
}

}  // namespace boomsph
