// See pinocchio_model.hpp.

#include "pinocchio_model.hpp"

#include <pinocchio/multibody.hpp>

#include <stdexcept>
#include <string>

namespace drakeloop {
namespace {

using RowMajor3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;

pinocchio::JointModel Joint(int type, const Eigen::Vector3d& axis) {
  switch (type) {
    case 0: return pinocchio::JointModelRX();
    case 1: return pinocchio::JointModelRY();
    case 2: return pinocchio::JointModelRZ();
    case 3: return pinocchio::JointModelRevoluteUnaligned(axis);
    case 4: return pinocchio::JointModelPX();
    case 5: return pinocchio::JointModelPY();
    case 6: return pinocchio::JointModelPZ();
    case 7: return pinocchio::JointModelPrismaticUnaligned(axis);
    default: throw std::invalid_argument("unknown joint type " + std::to_string(type));
  }
}

}  // namespace

pinocchio::Model ModelFromDescription(const double*& d) {
  pinocchio::Model model;
  const int joints = static_cast<int>(d[0]);
  model.gravity = pinocchio::Motion(Eigen::Map<const Eigen::Vector3d>(d + 1),
                                    Eigen::Map<const Eigen::Vector3d>(d + 4));
  d += 7;
  Eigen::VectorXd armature(joints);
  for (int i = 0; i < joints; ++i) {
    const auto parent = static_cast<pinocchio::JointIndex>(d[0]);
    const int type = static_cast<int>(d[1]);
    const Eigen::Vector3d axis = Eigen::Map<const Eigen::Vector3d>(d + 2);
    const pinocchio::SE3 placement(Eigen::Map<const RowMajor3>(d + 5),
                                   Eigen::Map<const Eigen::Vector3d>(d + 14));
    d += 17;
    const auto joint = model.addJoint(parent, Joint(type, axis), placement,
                                      "joint_" + std::to_string(i + 1));
    // assigned, not appended to the joint: the same numbers as the Python model's
    model.inertias[joint] = pinocchio::Inertia(
        d[0], Eigen::Map<const Eigen::Vector3d>(d + 1),
        pinocchio::Symmetric3(Eigen::Matrix3d(Eigen::Map<const RowMajor3>(d + 4))));
    armature[i] = d[13];
    d += 14;
  }
  model.armature = armature;
  return model;
}

}  // namespace drakeloop
