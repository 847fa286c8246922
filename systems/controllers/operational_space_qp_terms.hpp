// The pinocchio half of the compiled QP step (operational_space_qp_terms.cpp),
// in its own translation unit so that it compiles beside the proxsuite half.
#pragma once

namespace drakeloop {

// A robot from its flat description: `pinocchio_native.RobotDescription`'s
// (pinocchio_model.hpp), then the task frame [parent joint, placement (R
// row-major, 9; p, 3)]. Throws what ModelFromDescription throws. Never freed
// (see the Python side).
void* MakeRobot(const double* description);

int RobotDofs(const void* robot);

// At (q, v): crba's M (upper triangle; n × n), h = C q̇ + g (n), the task frame's
// J (6 × n) and J̇ q̇ (6), [linear; angular] in the world (LOCAL_WORLD_ALIGNED);
// matrices row-major.
void RobotTerms(void* robot, const double* q, const double* v, double* crba, double* h,
                double* J, double* drift);

}  // namespace drakeloop
