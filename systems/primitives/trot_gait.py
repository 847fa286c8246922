"""A trotting gait's joint offsets as a function of time: the periodic prior a
locomotion policy corrects (Lee et al. 2020, "Learning quadrupedal locomotion
over challenging terrain", ANYmal's policies after the actuator-net slides:
a fixed-frequency foot trajectory generator plus the policy's residuals; here
in joint space, without inverse kinematics)."""

import numpy as np
from pydrake.systems.framework import BasicVector, LeafSystem


class TrotGait(LeafSystem):
    """offset (n, rad) = d ⊙ [lift·max(sin φ_leg, 0) − push·max(−sin φ_leg, 0)]
    per joint of its leg, φ_leg = 2π·f·t + φ₀,leg; phase (2) = [sin, cos] of
    2π·f·t.

    .. pydrake_system::

        name: TrotGait
        output_ports:
        - offset
        - phase

    Each leg is in swing for half a period (it folds by `lift`: its foot rises)
    and in stance for the other half (it extends by `push`, carrying the robot
    on two legs). Diagonal legs share a phase; the two pairs are half a period
    apart (`leg_phase` 0 or π).

    Args:
        fold: d (n), per joint: how much it turns, in units of lift, when its
            leg folds (e.g. 0 at the hip's abduction, ±1 at the hip's flexion,
            ±2 at the knee, signed so that the foot rises).
        leg_of_joint: n leg indices (the leg each joint is on).
        leg_phase: one phase per leg (rad).
        frequency: f (Hz).
        lift, push: rad (per unit of fold).
    """

    def __init__(self, fold, leg_of_joint, leg_phase, frequency: float, lift: float,
                 push: float):
        super().__init__()
        self._fold = np.asarray(fold, float)
        self._phase0 = np.asarray(leg_phase, float)[np.asarray(leg_of_joint)]
        self._omega = 2.0 * np.pi * float(frequency)
        self._lift, self._push = float(lift), float(push)
        self.DeclareVectorOutputPort("offset", len(self._fold), self._CalcOffset)
        self.DeclareVectorOutputPort("phase", 2, self._CalcPhase)

    def _CalcOffset(self, context, output: BasicVector):
        s = np.sin(self._omega * context.get_time() + self._phase0)
        output.SetFromVector(self._fold * (self._lift * np.maximum(s, 0.0)
                                           - self._push * np.maximum(-s, 0.0)))

    def _CalcPhase(self, context, output: BasicVector):
        angle = self._omega * context.get_time()
        output.SetFromVector([np.sin(angle), np.cos(angle)])
