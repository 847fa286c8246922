"""The discrete primitive against its equations, integrated independently, and
against the properties a point attractor must have."""

import json

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from drakeloop.errors import InputError
from drakeloop.systems.primitives import discrete_dmp as dut

T = np.arange(0.0, 1.0005, 0.001)
MINIMUM_JERK = 10 * T ** 3 - 15 * T ** 4 + 6 * T ** 5  # 0 → 1, at rest at both ends


def _Equations(dmp, start, goal, tau):
    """The docstring's equations for one DoF, written out again for solve_ivp."""
    g = dmp.gains
    centers = np.exp(-g.alpha_x * np.linspace(0, 1, dmp.weights.shape[1]))
    gaps = np.abs(np.diff(centers))
    widths = np.log(2.0) / (np.append(gaps, gaps[-1]) / 2) ** 2  # overlap 0.5
    k = (goal - start) / dmp.demonstrated_amplitude[0]

    def Rhs(t, s):
        x, y, z = s
        psi = np.exp(-widths * (x - centers) ** 2)
        f = x * psi @ dmp.weights[0] / psi.sum()
        G = goal - (goal - start) * x + k * f
        return [-g.alpha_x * x / tau, z / tau, g.alpha_z * (g.beta_z * (G - y) - z) / tau]
    return Rhs


def test_the_rollout_solves_the_equations():
    dmp = dut.Imitate(T, 0.3 + 0.5 * MINIMUM_JERK, 15)
    rollout = dmp.Rollout(T, start=[0.1], goal=[0.9], duration=1.3)
    solution = solve_ivp(_Equations(dmp, 0.1, 0.9, 1.3), (0, 1.0), [1.0, 0.1, 0.0],
                         t_eval=T, rtol=1e-11, atol=1e-12, method="DOP853")
    np.testing.assert_allclose(rollout.position[:, 0], solution.y[1], atol=2e-6)
    np.testing.assert_allclose(rollout.velocity[:, 0], solution.y[2] / 1.3, atol=2e-4)


def test_it_converges_to_the_goal_from_any_start_whatever_the_weights():
    rng = np.random.default_rng(4)
    times = np.arange(0.0, 6.0, 0.002)
    for _ in range(5):
        dmp = dut.DiscreteDmp(rng.normal(0, 3, (3, 20)), rng.normal(size=3),
                              rng.normal(size=3), 1.0, rng.normal(size=3), [False] * 3)
        start, goal = rng.uniform(-2, 2, 3), rng.uniform(-2, 2, 3)
        rollout = dmp.Rollout(times, start=start, goal=goal)
        np.testing.assert_allclose(rollout.position[-1], goal, atol=1e-6)
        np.testing.assert_allclose(rollout.velocity[-1], 0.0, atol=1e-5)


def test_a_longer_duration_gives_the_same_path_in_scaled_time():
    dmp = dut.Imitate(T, np.sin(np.pi * T) ** 2 + MINIMUM_JERK, 20)
    slow = dmp.Rollout(np.linspace(0.0, 2.5, 2501), duration=2.5)
    fast = dmp.Rollout(np.linspace(0.0, 1.0, 2501))
    np.testing.assert_allclose(slow.position, fast.position, atol=1e-5)
    np.testing.assert_allclose(slow.velocity, fast.velocity / 2.5, atol=1e-4)


def test_the_demonstration_is_reproduced_within_the_movement_primitives_bound():
    """cos(2πt) over 1 s at 1 ms with 30 weights (movement_primitives' own test
    allows 1.5e-2; issue 21's target is 1.5e-3). It returns to its start, so
    its forcing is not scaled."""
    demonstration = np.cos(2 * np.pi * T)
    dmp = dut.Imitate(T, demonstration, 30)
    assert dmp.flat[0]
    assert np.abs(dmp.Rollout(T).position[:, 0] - demonstration).max() < 1.5e-3
    lwr = dut.Imitate(T, demonstration, 30, method="lwr")
    assert np.abs(lwr.Rollout(T).position[:, 0] - demonstration).max() < 3e-2


def test_a_goal_moved_closer_to_the_start_scales_the_motion_and_does_not_overshoot():
    """y − y₀ = k (y_d − y₀_d): a demonstration that never overshoots gives a
    motion that never overshoots; the unscaled forcing (the primitive marked
    flat, k = 1) pushes past the closer goal."""
    dmp = dut.Imitate(T, MINIMUM_JERK, 20)
    reproduced = dmp.Rollout(T).position[:, 0]
    closer = dmp.Rollout(T, goal=[0.1]).position[:, 0]
    np.testing.assert_allclose(closer, 0.1 * reproduced, atol=1e-12)
    assert reproduced.max() < 1 + 1e-4  # the fit's own overshoot
    assert closer.max() <= 0.1 * reproduced.max() + 1e-12
    unscaled = dut.DiscreteDmp(dmp.weights, dmp.start, dmp.goal, dmp.duration,
                               dmp.demonstrated_amplitude, [True])
    assert unscaled.Rollout(T, goal=[0.1]).position[:, 0].max() > 0.12  # 28 % past


def test_it_generalises_to_a_new_goal_and_duration_in_several_dofs():
    demonstration = np.stack([MINIMUM_JERK, -2 * MINIMUM_JERK + np.sin(np.pi * T) ** 2], 1)
    dmp = dut.Imitate(T, demonstration, 25)
    times = np.arange(0.0, 2.0005, 0.001)
    rollout = dmp.Rollout(times, goal=[3.0, 1.0], duration=2.0)
    expected = np.stack([3.0 * MINIMUM_JERK, -0.5 * demonstration[:, 1]], 1)
    np.testing.assert_allclose(rollout.position[::2], expected, atol=2e-3)


def test_json_round_trip_and_bad_files(tmp_path):
    dmp = dut.Imitate(T, MINIMUM_JERK, 10)
    path = tmp_path / "dmp.json"
    path.write_text(json.dumps(dmp.ToJson()))
    again = dut.LoadDmp(path)
    np.testing.assert_array_equal(again.weights, dmp.weights)
    np.testing.assert_array_equal(again.Rollout(T).position, dmp.Rollout(T).position)
    data = dmp.ToJson()
    data["weights"][0][3] = float("nan")
    path.write_text(json.dumps(data))
    with pytest.raises(InputError, match="dmp.json: weights must be finite"):
        dut.LoadDmp(path)
    del data["goal"]
    path.write_text(json.dumps(data))
    with pytest.raises(InputError, match="dmp.json: field 'goal' is missing"):
        dut.LoadDmp(path)


def _CutDemonstration():
    """Two joints, 1.5 s at 1 kHz, cut from a longer motion: the first at rest at
    its first sample (a minimum-jerk rise), the second moving at 0.33 rad/s."""
    t = np.arange(0.0, 1.5005, 0.001)
    s = t / 1.5
    rise = 0.8 * (10 * s ** 3 - 15 * s ** 4 + 6 * s ** 5)
    # 0.4 sin(ω t + φ) seen from t = 0: velocity 0.4 ω cos φ = 0.33 rad/s there
    omega, phase = 2.0, np.arccos(0.33 / 0.8)
    moving = 0.4 * np.sin(omega * t + phase) - 0.4 * np.sin(phase)
    return t, np.stack([rise, moving], 1)


def test_a_demonstration_cut_from_a_longer_motion_is_reproduced_from_its_start():
    t, demo = _CutDemonstration()
    dmp = dut.Imitate(t, demo, 30)
    np.testing.assert_allclose(dmp.start_velocity, [0.0, 0.33], atol=1e-5)
    rollout = dmp.Rollout(t)
    rms = np.sqrt(np.mean((rollout.position - demo) ** 2, axis=0))
    assert np.all(rms < 1.5e-3), rms  # the target, with 30 weights
    assert rollout.velocity[0] == pytest.approx([0.0, 0.33], abs=1e-5)
    # from rest (as before) the moving joint was several mrad off
    at_rest = dut.DiscreteDmp(dmp.weights, dmp.start, dmp.goal, dmp.duration,
                              dmp.demonstrated_amplitude, dmp.flat, dmp.gains)
    old = np.sqrt(np.mean((at_rest.Rollout(t).position - demo) ** 2, axis=0))
    assert old[1] > 3 * rms[1]


def test_held_to_its_start_acceleration_the_primitive_starts_as_the_demonstration():
    """0 (a minimum-jerk start) and −0.4·ω²·sin φ (the cut sine), where the
    free fit starts 0.5-0.7 rad/s² off; within the issue's 1.5 mrad RMS still."""
    t, demo = _CutDemonstration()
    expected = [0.0, -0.4 * 2.0 ** 2 * np.sin(np.arccos(0.33 / 0.8))]
    free = dut.Imitate(t, demo, 30).Rollout(t)
    assert np.all(np.abs(free.acceleration[0] - expected) > 0.5)
    held = dut.Imitate(t, demo, 30, start_acceleration=True).Rollout(t)
    assert held.acceleration[0] == pytest.approx(expected, abs=0.02)
    assert held.velocity[0] == pytest.approx([0.0, 0.33], abs=1e-5)
    assert np.all(np.sqrt(np.mean((held.position - demo) ** 2, axis=0)) < 1.5e-3)
    with pytest.raises(InputError, match="start_acceleration is held by the ridge fit"):
        dut.Imitate(t, demo, 30, method="lwr", start_acceleration=True)


def test_the_start_velocity_scales_with_the_goal_and_the_tempo():
    """y − y₀ = k (y_d − y₀_d) retimed by τ/τ_d: ẏ(0) = k (τ_d / τ) ẏ₀_d."""
    t, demo = _CutDemonstration()
    dmp = dut.Imitate(t, demo[:, :1] + 0.5 * t[:, None], 30)  # leaves at 0.5 rad/s
    k, tau = 2.0, 3.0
    goal = dmp.start + k * dmp.demonstrated_amplitude
    times = np.arange(0.0, tau + 5e-4, 0.001)
    rollout = dmp.Rollout(times, goal=goal, duration=tau)
    assert rollout.velocity[0, 0] == pytest.approx(k * 1.5 / tau * dmp.start_velocity[0],
                                                   rel=1e-9)
    scaled = dmp.start + k * (dmp.Rollout(t).position - dmp.start)
    # to the integration's error on the two grids (G's curvature in a sample)
    np.testing.assert_allclose(rollout.position[::2], scaled, atol=1e-5)


def test_the_start_velocity_survives_json_and_older_files_start_at_rest(tmp_path):
    t, demo = _CutDemonstration()
    dmp = dut.Imitate(t, demo, 12)
    again = dut.DmpFromJson(json.loads(json.dumps(dmp.ToJson())))
    np.testing.assert_array_equal(again.start_velocity, dmp.start_velocity)
    older = dmp.ToJson()
    del older["start_velocity"]
    np.testing.assert_array_equal(dut.DmpFromJson(older).start_velocity, [0.0, 0.0])
