// The pinocchio half of the compiled QP step (operational_space_qp_terms.cpp),
// in its own translation unit so that it compiles beside the proxsuite half.
#pragma once

namespace drakeloop {

// A robot from its flat description (RobotDescription in _compiled_qp_step.py):
// [number of joints, gravity (linear, angular)], then per joint [parent, type
// (0–2 revolute about x, y, z, 3 revolute about `axis`), axis (3), placement in
// the parent (R row-major, 9; p, 3), mass, centre of mass (3), rotational
// inertia at the centre of mass (9), armature], then the task frame [parent
// joint, placement (12)]. Throws std::invalid_argument on an unknown joint type.
// Never freed (see the Python side).
void* MakeRobot(const double* description);

int RobotDofs(const void* robot);

// At (q, v): crba's M (upper triangle; n × n), h = C q̇ + g (n), the task frame's
// J (6 × n) and J̇ q̇ (6), [linear; angular] in the world (LOCAL_WORLD_ALIGNED);
// matrices row-major.
void RobotTerms(void* robot, const double* q, const double* v, double* crba, double* h,
                double* J, double* drift);

}  // namespace drakeloop
