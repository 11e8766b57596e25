#pragma once
// The towed boom's path as the case gives it, before any particle exists: its tow speed (the
// SpeedRamp that Boom follows), its horizontal extent in its body frame, and where that path
// meets the inlet. Plain functions of the case, for the case loader's checks and for Boom.
#include <utility>

#include "flume/case.hpp"
#include "flume/speed_ramp.hpp"

namespace boomsph {

/// The tow speed of a boom: boom.speed reached over boom.ramp, rising at boom.speed_ramp up to
/// boom.speed_max once the boom has met the oil.
SpeedRamp tow_ramp(const BoomDef& b);

/// The boom's horizontal extent in its body frame (origin at the float's centre): the float and
/// the skirt at its angle, or the custom shapes.
std::pair<double, double> boom_x_extent(const BoomDef& b);

/// The first time at which the towed boom (its extent widened by dx on each side) reaches the
/// inlet's zone while the inlet still pours (t <= inlet.duration) and the run goes on
/// (t <= time.end), the tow taken at its speed before any rise and ending at boom.x_end; negative
/// if it never does (or the case has no boom or no inlet).
double boom_meets_pouring_inlet(const Case& c);

}  // namespace boomsph
