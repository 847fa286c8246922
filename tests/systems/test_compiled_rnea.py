"""The compiled batch RNEA against pinocchio's own `rnea`, sample by sample, on
a model with every joint type the C++ builds."""

import numpy as np
import pinocchio as pin
import pytest

from drakeloop.systems.compiled_function import Compiler

pytestmark = pytest.mark.skipif(Compiler() is None, reason="no C++ compiler")


def _Tree():
    """A branched tree: revolute about x, y, z and a skew axis, prismatic along
    x, y, z and a skew axis, random placements and inertias, gravity not along z
    and an armature."""
    model = pin.Model()
    joints = [(0, pin.JointModelRX()), (1, pin.JointModelRY()), (2, pin.JointModelPZ()),
              (1, pin.JointModelRevoluteUnaligned(np.array([0.0, 0.6, 0.8]))),
              (4, pin.JointModelRZ()), (5, pin.JointModelPX()), (6, pin.JointModelPY()),
              (3, pin.JointModelPrismaticUnaligned(np.array([0.48, 0.6, 0.64])))]
    pin.seed(3)
    for k, (parent, joint) in enumerate(joints):
        j = model.addJoint(parent, joint, pin.SE3.Random(), f"j{k}")
        model.appendBodyToJoint(j, pin.Inertia.Random(), pin.SE3.Random())
    model.gravity.linear = np.array([0.5, -1.0, -9.7])
    model.armature = np.random.default_rng(4).uniform(0.0, 0.2, model.nv)
    return model


def test_every_sample_is_pinocchios_rnea():
    from drakeloop.systems.compiled_rnea import CompiledRnea
    model = _Tree()
    data = model.createData()
    rng = np.random.default_rng(5)
    q, v, a = (rng.uniform(-2.0, 2.0, (50, model.nv)) for _ in range(3))
    expected = np.array([pin.rnea(model, data, *x) for x in zip(q, v, a)])
    np.testing.assert_array_equal(CompiledRnea(model)(q, v, a), expected)


def test_a_joint_it_does_not_build_is_named():
    from drakeloop.systems.compiled_rnea import CompiledRnea
    model = pin.Model()
    model.addJoint(0, pin.JointModelSpherical(), pin.SE3.Identity(), "ball")
    with pytest.raises(ValueError, match="'ball'.*JointModelSpherical"):
        CompiledRnea(model)
