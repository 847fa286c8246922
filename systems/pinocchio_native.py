"""What the compiled steps need of pinocchio: a robot's Model as numbers their C++
rebuilds it from (`RobotDescription`, read by `pinocchio_model.cpp`), and the
build of a library against the pin wheel's headers and its compiled algorithms
(`PinocchioLibrary`).

Numbers, not pinocchio's text serialisation: reading that compiles boost's
serialisation templates, a minute of the build on 2 cores.
"""

import functools
from pathlib import Path

import casadi
import numpy as np

from drakeloop.systems.compiled_function import Build

MODEL_SOURCE = Path(__file__).with_name("pinocchio_model.cpp")
_DEFINES = ["-DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION", "-DBOOST_MPL_LIMIT_LIST_SIZE=30",
            "-DBOOST_MPL_LIMIT_VECTOR_SIZE=30", "-DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS",
            "-DBOOST_FUSION_INVOKE_MAX_ARITY=12"]  # pinocchio's CMake targets'
_JOINT_TYPES = {"JointModelRX": 0, "JointModelRY": 1, "JointModelRZ": 2,
                "JointModelRevoluteUnaligned": 3, "JointModelPX": 4, "JointModelPY": 5,
                "JointModelPZ": 6, "JointModelPrismaticUnaligned": 7}


def RobotDescription(model) -> list[float]:
    """The joints' tree, types, placements, inertias and armature and the
    gravity of a pin.Model, its own numbers, in `pinocchio_model.hpp`'s layout.

    Raises:
        ValueError: a joint other than a one-DoF revolute or prismatic one.
    """
    numbers = [model.njoints - 1, *model.gravity.linear, *model.gravity.angular]
    for i in range(1, model.njoints):
        joint = model.joints[i]
        kind = joint.shortname()
        if kind not in _JOINT_TYPES:
            raise ValueError(f"joint {model.names[i]!r}: the compiled steps build "
                             f"revolute and prismatic joints, not {kind}")
        axis = joint.extract().axis if kind.endswith("Unaligned") else np.zeros(3)
        placement, inertia = model.jointPlacements[i], model.inertias[i]
        numbers += [model.parents[i], _JOINT_TYPES[kind], *axis,
                    *placement.rotation.ravel(), *placement.translation,
                    inertia.mass, *inertia.lever, *inertia.inertia.ravel(),
                    model.armature[joint.idx_v]]
    return numbers


def _Prefix() -> Path:
    import pinocchio
    return Path(pinocchio.__file__).parents[4]  # <prefix>/lib/python3.x/site-packages


@functools.cache
def PinocchioLibrary(name: str, sources: tuple[Path, ...], versions: str = "") -> Path:
    """`compiled_function.Build` of `sources` and `pinocchio_model.cpp` against
    the pin wheel's headers (and those beside it in its prefix, proxsuite's
    among them; Eigen from casadi's) and libpinocchio_default, once per machine."""
    import pinocchio
    prefix = _Prefix()
    lib = prefix / "lib"
    eigen = Path(casadi.__file__).parent / "include" / "eigen3"
    return Build(name, [MODEL_SOURCE, *sources], [
        "-O2", "-std=c++17", "-fPIC", f"-I{prefix / 'include'}", f"-I{eigen}",
        *_DEFINES], ["-Wl,-Bsymbolic", f"-L{lib}", "-lpinocchio_default",
                     f"-Wl,-rpath,{lib}"],
        f"pin {pinocchio.__version__}, casadi {casadi.__version__}, {versions}")
