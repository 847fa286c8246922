// A pinocchio Model from the flat description `pinocchio_native.RobotDescription`
// writes: what the compiled steps build their robot from, instead of pinocchio's
// serialisation (which alone took a minute to compile).
#pragma once

#include <pinocchio/multibody.hpp>

namespace drakeloop {

// Reads [number of joints, gravity (linear, angular)], then per joint [parent,
// type (0–2 revolute about x, y, z, 3 revolute about `axis`, 4–7 the same
// prismatic), axis (3), placement in the parent (R row-major, 9; p, 3), mass,
// centre of mass (3), rotational inertia at the centre of mass (9), armature],
// and moves `description` past them. Throws std::invalid_argument on an unknown
// joint type.
pinocchio::Model ModelFromDescription(const double*& description);

}  // namespace drakeloop
