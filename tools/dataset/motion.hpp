// How far a push moved an object, and the thresholds behind "moved nothing" and "tipped".
#pragma once

#include "pushgn/geometry.hpp"
#include "pushgn/types.hpp"

namespace pushgn::data {

// An object moved if its centre travelled kMovedDistance or it turned kMovedAngle (pushgn/geometry.hpp).
using pushgn::kMovedAngle;
using pushgn::kMovedDistance;
// An object tipped (non-planar motion) if its up axis tilted by more than this (radians, 5 degrees).
inline constexpr double kTippedTilt = 0.087266462599716477;

// Distance between the centres (metres).
double position_change(const Object& before, const Object& after);
// How far an object turned is pushgn::orientation_change (pushgn/geometry.hpp).
using pushgn::orientation_change;
// Angle by which the object's rotation tilted world up (radians); 0 for any rotation about z. A
// cylinder's: the change of its axis line's angle to the vertical (rolling on its side is no tilt).
double tilt_change(const Object& before, const Object& after);
// True if no object moved by kMovedDistance or turned by kMovedAngle.
bool moved_nothing(const PushRecord& record);
// True if some object tilted by more than kTippedTilt.
bool any_tipped(const PushRecord& record);
// True if some box's z axis is more than kTippedTilt from world up, before or after the push (a box
// that has tipped at this or some earlier push and lies on another face), or a cylinder tipped in
// this push (a lying cylinder rests in its own pose: only the push that tips one is off base).
bool any_off_base(const PushRecord& record);
// True if some box's z axis is more than kTippedTilt from world up in `scene`.
bool any_off_base(const Scene& scene);

}  // namespace pushgn::data
