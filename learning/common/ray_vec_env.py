"""SB3's vectorised environment with each environment in a Ray actor: PPO's
rollouts on a cluster (`optimisation.executor.StartRay`: at `address`, or a
local Ray of `workers` CPUs).

The actors do what `SubprocVecEnv`'s worker processes do (SB3 2.x: an ended
episode's last observation in `info["terminal_observation"]`, then a reset;
`TimeLimit.truncated`; seeds and options used at the next reset only), so a
run gives the same rollouts on either, seed for seed. Written here because SB3
has no Ray vectorised environment and RLlib would replace SB3's PPO, not carry
it.
"""

import numpy as np
from stable_baselines3.common.vec_env.base_vec_env import VecEnv

from drakeloop.optimisation.executor import StartRay


class _EnvironmentActor:
    """One environment, built in the actor from its (cloudpickled) factory."""

    def __init__(self, make_env):
        from stable_baselines3.common.vec_env.patch_gym import _patch_env
        self._env = _patch_env(make_env())

    def Spaces(self):
        return self._env.observation_space, self._env.action_space

    def Step(self, action):
        observation, reward, terminated, truncated, info = self._env.step(action)
        done = terminated or truncated
        info["TimeLimit.truncated"] = truncated and not terminated
        reset_info = {}
        if done:
            info["terminal_observation"] = observation
            observation, reset_info = self._env.reset()
        return observation, reward, done, info, reset_info

    def Reset(self, seed, options):
        return self._env.reset(seed=seed, **({"options": options} if options else {}))

    def Method(self, name, args, kwargs):
        return self._env.get_wrapper_attr(name)(*args, **kwargs)

    def Attribute(self, name):
        return self._env.get_wrapper_attr(name)

    def HasAttribute(self, name):
        try:
            self._env.get_wrapper_attr(name)
            return True
        except AttributeError:
            return False

    def SetAttribute(self, name, value):
        setattr(self._env, name, value)

    def IsWrapped(self, wrapper_class):
        from stable_baselines3.common.env_util import is_wrapped
        return is_wrapped(self._env, wrapper_class)

    def Close(self):
        self._env.close()


class RayVecEnv(VecEnv):
    """`env_fns` (environment factories), one Ray actor (1 CPU) each."""

    def __init__(self, env_fns, address=None):
        self._ray = ray = StartRay(address, len(env_fns))
        actor = ray.remote(num_cpus=1)(_EnvironmentActor)
        self._actors = [actor.remote(fn) for fn in env_fns]
        self._pending = None
        self.closed = False
        observation_space, action_space = ray.get(self._actors[0].Spaces.remote())
        super().__init__(len(env_fns), observation_space, action_space)

    def _Get(self, calls):
        return self._ray.get(list(calls))

    def step_async(self, actions):
        self._pending = [a.Step.remote(action) for a, action in zip(self._actors, actions)]

    def step_wait(self):
        results, self._pending = self._Get(self._pending), None
        observations, rewards, dones, infos, self.reset_infos = zip(*results)
        return np.stack(observations), np.stack(rewards), np.stack(dones), infos

    def reset(self):
        results = self._Get(a.Reset.remote(self._seeds[i], self._options[i])
                            for i, a in enumerate(self._actors))
        observations, self.reset_infos = zip(*results)
        self._reset_seeds()
        self._reset_options()
        return np.stack(observations)

    def close(self):
        if self.closed:
            return
        if self._pending is not None:
            self._Get(self._pending)
        self._Get(a.Close.remote() for a in self._actors)
        for a in self._actors:
            self._ray.kill(a)
        self.closed = True

    def _Targets(self, indices):
        return [self._actors[i] for i in self._get_indices(indices)]

    def has_attr(self, attr_name):
        return all(self._Get(a.HasAttribute.remote(attr_name) for a in self._actors))

    def get_attr(self, attr_name, indices=None):
        return self._Get(a.Attribute.remote(attr_name) for a in self._Targets(indices))

    def set_attr(self, attr_name, value, indices=None):
        self._Get(a.SetAttribute.remote(attr_name, value) for a in self._Targets(indices))

    def env_method(self, method_name, *method_args, indices=None, **method_kwargs):
        return self._Get(a.Method.remote(method_name, method_args, method_kwargs)
                         for a in self._Targets(indices))

    def env_is_wrapped(self, wrapper_class, indices=None):
        return self._Get(a.IsWrapped.remote(wrapper_class) for a in self._Targets(indices))


def VecEnvKeywords(backend: str, workers: int, address=None) -> dict:
    """`make_vec_env`'s keywords for a backend: "ray", the environments in Ray
    actors (on the cluster at `address`); "local", in subprocesses when
    `workers` > 1, else in this process."""
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv
    if backend == "ray":
        return dict(vec_env_cls=RayVecEnv, vec_env_kwargs=dict(address=address))
    return dict(vec_env_cls=SubprocVecEnv if workers > 1 else DummyVecEnv)
