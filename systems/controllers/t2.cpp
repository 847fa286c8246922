// pinocchio's terms for the compiled QP step (see operational_space_qp_terms.hpp).

#include "operational_space_qp_terms.hpp"

#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody.hpp>

namespace drakeloop {
namespace {

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct Robot {
  pinocchio::Model model;
  pinocchio::Data data;
  Eigen::MatrixXd J;  // column-major, as pinocchio fills it
  Eigen::VectorXd zero;
};

}  // namespace

void* MakeRobot(const std::string& model_text) {
  auto* robot = new Robot();
  
  robot->data = pinocchio::Data(robot->model);
  robot->J = Eigen::MatrixXd::Zero(6, robot->model.nv);
  robot->zero = Eigen::VectorXd::Zero(robot->model.nv);
  return robot;
}

int RobotDofs(const void* robot) { return static_cast<const Robot*>(robot)->model.nv; }

void RobotTerms(void* robot_, int frame, const double* q, const double* v, double* crba,
                double* h, double* J, double* drift) {
  Robot& robot = *static_cast<Robot*>(robot_);
  const pinocchio::Model& model = robot.model;
  pinocchio::Data& data = robot.data;
  const int n = model.nv;
  Eigen::Map<const Eigen::VectorXd> Q(q, n), V(v, n);
  // the order of the Python path's calls (OperationalSpaceQpController._Fill)
  pinocchio::forwardKinematics(model, data, Q, V, robot.zero);
  pinocchio::updateFramePlacements(model, data);
  robot.J.setZero();
  pinocchio::computeFrameJacobian(model, data, Q, frame, pinocchio::LOCAL_WORLD_ALIGNED,
                                  robot.J);
  Eigen::Map<RowMajor>(J, 6, n) = robot.J;
  Eigen::Map<Eigen::Matrix<double, 6, 1>> drift_vector(drift);
  drift_vector = pinocchio::getFrameClassicalAcceleration(
                     model, data, frame, pinocchio::LOCAL_WORLD_ALIGNED)
                     .toVector();
  pinocchio::crba(model, data, Q);  // its upper triangle
  Eigen::Map<RowMajor>(crba, n, n) = data.M;
  Eigen::Map<Eigen::VectorXd>(h, n) = pinocchio::nonLinearEffects(model, data, Q, V);
}

}  // namespace drakeloop
