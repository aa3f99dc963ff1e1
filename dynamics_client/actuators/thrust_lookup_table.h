// SubSim's interpolated lookup table for propulsion (Braunl 2006 §13.7): measured
// thrust against the command, linear between the points, clamped to the end values
// beyond them (no extrapolation).
// Pure functions; thread safe; no allocation.
#pragma once

#include <span>

namespace bathyray {

// ys at x on the piecewise-linear curve through (xs[i], ys[i]); xs strictly
// increasing, xs.size() == ys.size() >= 1 (validated by MakeVehicleModel).
double InterpolateClamped(std::span<const double> xs, std::span<const double> ys, double x);

// The inverse: an x with InterpolateClamped(xs, ys, x) == y. ys must be monotonic
// (non-decreasing or non-increasing); on a flat stretch the first x is returned, and y
// beyond the range gives the end x nearest to it.
double InverseInterpolateClamped(std::span<const double> xs, std::span<const double> ys,
                                 double y);

}  // namespace bathyray
