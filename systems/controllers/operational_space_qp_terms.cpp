// pinocchio's terms for the compiled QP step (see operational_space_qp_terms.hpp).
//
// Every algorithm is called with the argument types of pinocchio's own
// instantiations (PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION): others compile the
// algorithms again, a minute longer.

#include "operational_space_qp_terms.hpp"

#include "../pinocchio_model.hpp"

#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody.hpp>

#include <memory>

namespace drakeloop {
namespace {

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct Robot {
  pinocchio::Model model;
  std::unique_ptr<pinocchio::Data> data;
  pinocchio::FrameIndex frame;
  Eigen::VectorXd q, v, zero;
  pinocchio::Data::Matrix6x J;  // column-major, as pinocchio fills it
};

}  // namespace

void* MakeRobot(const double* d) {
  auto robot = std::make_unique<Robot>();
  robot->model = ModelFromDescription(d);
  pinocchio::Model& model = robot->model;
  const auto parent = static_cast<pinocchio::JointIndex>(d[0]);
  const pinocchio::SE3 placement(
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d + 1),
      Eigen::Map<const Eigen::Vector3d>(d + 10));
  robot->frame = model.addFrame(
      pinocchio::Frame("task", parent, 0, placement, pinocchio::OP_FRAME));
  robot->data = std::make_unique<pinocchio::Data>(model);
  robot->q = robot->v = robot->zero = Eigen::VectorXd::Zero(model.nv);
  robot->J = pinocchio::Data::Matrix6x::Zero(6, model.nv);
  return robot.release();
}

int RobotDofs(const void* robot) { return static_cast<const Robot*>(robot)->model.nv; }

void RobotTerms(void* robot_, const double* q, const double* v, double* crba, double* h,
                double* J, double* drift) {
  Robot& robot = *static_cast<Robot*>(robot_);
  const pinocchio::Model& model = robot.model;
  pinocchio::Data& data = *robot.data;
  const int n = model.nv;
  robot.q = Eigen::Map<const Eigen::VectorXd>(q, n);
  robot.v = Eigen::Map<const Eigen::VectorXd>(v, n);
  const Eigen::Ref<const Eigen::VectorXd> Q(robot.q), V(robot.v), zero(robot.zero);
  // the order of the Python path's calls (OperationalSpaceQpController._Fill)
  pinocchio::forwardKinematics(model, data, Q, V, zero);
  pinocchio::updateFramePlacements(model, data);
  robot.J.setZero();
  pinocchio::computeFrameJacobian(model, data, robot.q, robot.frame,
                                  pinocchio::LOCAL_WORLD_ALIGNED, robot.J);
  Eigen::Map<RowMajor>(J, 6, n) = robot.J;
  Eigen::Map<Eigen::Matrix<double, 6, 1>> drift_vector(drift);
  drift_vector = pinocchio::getFrameClassicalAcceleration(
                     model, data, robot.frame, pinocchio::LOCAL_WORLD_ALIGNED)
                     .toVector();
  pinocchio::crba(model, data, Q);  // its upper triangle
  Eigen::Map<RowMajor>(crba, n, n) = data.M;
  Eigen::Map<Eigen::VectorXd>(h, n) = pinocchio::nonLinearEffects(model, data, Q, V);
}

}  // namespace drakeloop
