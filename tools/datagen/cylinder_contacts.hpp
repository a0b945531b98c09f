// Contacts of cylinders with boxes and other cylinders, in place of MuJoCo 2.2.2's libccd (MPR).
//
// Why: MPR finds one penetration direction by a portal search, which is sound for shallow
// contacts of round shapes but not for a flat face pressed against an end disc. A pusher driving
// a lying cylinder end-on sinks a few millimetres into it (soft contacts), the normal then flips
// towards the rim, the pusher presses the cylinder into the table and the cylinder is thrown at
// up to 5 m/s: 3.4 % of end-on pushes of lying cylinders moved them over 30 cm (up to 5.6 m),
// where physics allows about 25 cm (docs/data-spec-v4.md, section 2.3). Here the cylinder is a
// 32-sided prism of the cylinder's area and the contact comes from the separating-axis test
// with face clipping, as MuJoCo's own box-box contact: the normal is the axis of least
// penetration, and a face contact gets up to 8 points.
//
// Plane-cylinder contacts stay MuJoCo's analytic ones (the true circle on the table).
#pragma once

#include <mujoco/mujoco.h>

namespace pushgn::datagen {

// Sides of the prism that stands for a cylinder in cylinder-box and cylinder-cylinder contacts.
inline constexpr int kCylinderContactSides = 32;

// MuJoCo collision function (mjfCollision) for g1 a cylinder and g2 a box or a cylinder: writes up
// to 8 contacts (normal from g1 to g2) and returns their count.
int cylinder_contacts(const mjModel* m, const mjData* d, mjContact* con, int g1, int g2, mjtNum margin);

// Installs cylinder_contacts into MuJoCo's collision table for the cylinder-box and
// cylinder-cylinder pairs (process-wide, idempotent, thread-safe); compile_mjcf calls it.
void install_cylinder_contacts();

}  // namespace pushgn::datagen
