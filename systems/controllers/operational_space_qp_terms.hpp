// The pinocchio half of the compiled QP step (operational_space_qp_terms.cpp),
// in its own translation unit so that it compiles beside the proxsuite half.
#pragma once

#include <string>

namespace drakeloop {

// A robot from pinocchio's text serialisation of its Model (Model.saveToString
// in Python); throws what pinocchio throws. Never freed (see the Python side).
void* MakeRobot(const std::string& model_text);

int RobotDofs(const void* robot);

// At (q, v): crba's M (upper triangle; n × n), h = C q̇ + g (n), the frame's J
// (6 × n) and J̇ q̇ (6), [linear; angular] in the world (LOCAL_WORLD_ALIGNED);
// matrices row-major.
void RobotTerms(void* robot, int frame, const double* q, const double* v, double* crba,
                double* h, double* J, double* drift);

}  // namespace drakeloop
