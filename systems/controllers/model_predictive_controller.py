"""A sampled-data controller around any policy (a callable from observation to
action, with `reset()`): it asks the policy once per control period and holds
the answer, as an MPC running at its own rate does."""

import numpy as np
from pydrake.systems.framework import LeafSystem


class ModelPredictiveController(LeafSystem):
    """`action` is the policy's answer to the `observation` at the start of the
    current control period. The policy is asked `lead` seconds before each
    period's boundary (and at initialisation): with `lead` less than a discrete
    plant's step, it sees the state the boundary sees, and the systems updated
    at the boundary already read the new action, as in an environment's `step`.

    Args:
        policy: observation (numpy) → action; `reset()` is called at
            initialisation.
        observation_size, action_size: the ports' sizes.
        period: the control period (s).
        lead: see above (s), in (0, period).

    .. pydrake_system::

        name: ModelPredictiveController
        input_ports:
        - observation
        output_ports:
        - action
    """

    def __init__(self, policy, observation_size: int, action_size: int, period: float,
                 lead: float):
        super().__init__()
        if not 0.0 < lead < period:
            raise ValueError(f"lead must be in (0, period), got {lead}")
        self._policy = policy
        self._observation = self.DeclareVectorInputPort("observation", observation_size)
        state = self.DeclareDiscreteState(action_size)
        self.DeclareInitializationDiscreteUpdateEvent(self._Initialise)
        self.DeclarePeriodicDiscreteUpdateEvent(period, period - lead, self._Ask)
        self.DeclareStateOutputPort("action", state)

    def _Initialise(self, context, discrete_state):
        self._policy.reset()
        self._Ask(context, discrete_state)

    def _Ask(self, context, discrete_state):
        action = self._policy(np.asarray(self._observation.Eval(context), np.float32))
        discrete_state.get_mutable_vector().SetFromVector(action)
