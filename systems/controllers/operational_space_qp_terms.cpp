// pinocchio's terms for the compiled QP step (see operational_space_qp_terms.hpp).
//
// The model is built here from numbers, not read with pinocchio's serialisation,
// and every algorithm is called with the argument types of pinocchio's own
// instantiations (PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION): both keep this file's
// build to seconds instead of a minute and a half.

#include "operational_space_qp_terms.hpp"

#include <pinocchio/algorithm/crba.hpp>
#include <pinocchio/algorithm/frames.hpp>
#include <pinocchio/algorithm/jacobian.hpp>
#include <pinocchio/algorithm/kinematics.hpp>
#include <pinocchio/algorithm/rnea.hpp>
#include <pinocchio/multibody.hpp>

#include <memory>
#include <stdexcept>
#include <string>

namespace drakeloop {
namespace {

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using RowMajor3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

struct Robot {
  pinocchio::Model model;
  std::unique_ptr<pinocchio::Data> data;
  pinocchio::FrameIndex frame;
  Eigen::VectorXd q, v, zero;
  pinocchio::Data::Matrix6x J;  // column-major, as pinocchio fills it
};

// Reads a placement (R row-major, p) and moves `d` past it.
pinocchio::SE3 ReadPlacement(const double*& d) {
  pinocchio::SE3 placement(Eigen::Map<const RowMajor3>(d), Eigen::Map<const Eigen::Vector3d>(d + 9));
  d += 12;
  return placement;
}

pinocchio::JointModel RevoluteJoint(int type, const Eigen::Vector3d& axis) {
  switch (type) {
    case 0: return pinocchio::JointModelRX();
    case 1: return pinocchio::JointModelRY();
    case 2: return pinocchio::JointModelRZ();
    case 3: return pinocchio::JointModelRevoluteUnaligned(axis);
    default: throw std::invalid_argument("unknown joint type " + std::to_string(type));
  }
}

}  // namespace

void* MakeRobot(const double* d) {
  auto robot = std::make_unique<Robot>();
  pinocchio::Model& model = robot->model;
  const int joints = static_cast<int>(d[0]);
  model.gravity = pinocchio::Motion(Eigen::Map<const Eigen::Vector3d>(d + 1),
                                    Eigen::Map<const Eigen::Vector3d>(d + 4));
  d += 7;
  Eigen::VectorXd armature(joints);
  for (int i = 0; i < joints; ++i) {
    const auto parent = static_cast<pinocchio::JointIndex>(d[0]);
    const int type = static_cast<int>(d[1]);
    const Eigen::Vector3d axis = Eigen::Map<const Eigen::Vector3d>(d + 2);
    d += 5;
    const pinocchio::SE3 placement = ReadPlacement(d);
    const auto joint = model.addJoint(parent, RevoluteJoint(type, axis), placement,
                                      "joint_" + std::to_string(i + 1));
    // assigned, not appended to the joint: the same numbers as the Python model's
    model.inertias[joint] = pinocchio::Inertia(
        d[0], Eigen::Map<const Eigen::Vector3d>(d + 1),
        pinocchio::Symmetric3(Eigen::Matrix3d(Eigen::Map<const RowMajor3>(d + 4))));
    armature[i] = d[13];
    d += 14;
  }
  model.armature = armature;
  const auto parent = static_cast<pinocchio::JointIndex>(d[0]);
  d += 1;
  robot->frame = model.addFrame(
      pinocchio::Frame("task", parent, 0, ReadPlacement(d), pinocchio::OP_FRAME));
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
