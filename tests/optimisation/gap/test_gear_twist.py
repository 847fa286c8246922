"""The gear's twist between a motor and a link encoder: on gears simulated here
by hand (a link on a spring, a late link channel, a play between the teeth)
the right effect is named with its value, and on the KUKA KR300's recordings
(../shared/data/kuka_kr300, read there) what the twist shows beside the
paper's parameters."""

from pathlib import Path

import numpy as np
import pytest

from drakeloop.errors import InputError
from drakeloop.optimisation.gap.gear_twist import CompareTwist, GearRecording, ReadKr300

KR300 = Path(__file__).resolve().parents[3] / ".." / "shared" / "data" / "kuka_kr300"
H, LOG_PERIOD = 1e-4, 0.004  # s: the simulation's step, the log's
RATIO, ROTOR = 100.0, 1e-3  # the gear's ratio, its rotor's inertia (kg·m²)


def _MotorMotion(seed, duration=10.0):
    """A multisine of the motor (rad at the link) and its rate, on the fine grid."""
    rng = np.random.default_rng(seed)
    t = np.arange(0.0, duration, H)
    frequencies = rng.uniform(0.2, 2.0, 5)
    phases = rng.uniform(0, 2 * np.pi, 5)
    q = sum(0.1 * np.sin(2 * np.pi * f * t + p) for f, p in zip(frequencies, phases))
    return t, q


def _Log(name, t, q_motor, q_link, transmitted, delay=0.0):
    """A 4 ms log: the motor torque from the gear's by the rotor's inertia, the
    link channel read `delay` s late."""
    v = np.gradient(q_motor, t)
    a = np.gradient(v, t)
    torque = transmitted / RATIO + ROTOR * RATIO * a
    link_logged = np.interp(t - delay, t, q_link)
    step = int(round(LOG_PERIOD / H))
    columns = [x[::step, None] for x in (q_motor, link_logged, v, torque)]
    return GearRecording(name, t[::step], *columns, np.array([RATIO]),
                         np.array([ROTOR]))


def _ElasticGear(seed, stiffness=2.0e4, damping=5.0, inertia=2.0):
    """A link of `inertia` on a spring and damper to the motor (semi-implicit
    Euler at 0.1 ms); the gear passes k·δ + c·δ̇."""
    t, q_m = _MotorMotion(seed)
    v_m = np.gradient(q_m, t)
    q, v = q_m[0], v_m[0]
    q_l, tau = np.empty_like(t), np.empty_like(t)
    for i in range(len(t)):
        tau[i] = stiffness * (q_m[i] - q) + damping * (v_m[i] - v)
        q_l[i] = q
        v += H * tau[i] / inertia
        q += H * v
    return _Log(f"elastic{seed}", t, q_m, q_l, tau)


def _LateLinkChannel(seed, delay=0.003):
    """A rigid gear whose link encoder reads `delay` s late; the gear passes
    the link's inertia torque."""
    t, q_m = _MotorMotion(seed)
    return _Log(f"late{seed}", t, q_m, q_m.copy(), 2.0 * np.gradient(
        np.gradient(q_m, t), t), delay)


def _Play(seed, width=0.002):
    """A link held by its friction until the motor takes up the play of
    `width` between the teeth (a play operator)."""
    t, q_m = _MotorMotion(seed)
    q_l, x = np.empty_like(t), q_m[0]
    for i, q in enumerate(q_m):
        x = min(max(x, q - width / 2), q + width / 2)
        q_l[i] = x
    return _Log(f"play{seed}", t, q_m, q_l, 5.0 * np.sign(np.gradient(q_m, t)))


def test_an_elastic_gear_is_named_with_its_stiffness():
    (axis,) = CompareTwist([_ElasticGear(0)], [_ElasticGear(1), _ElasticGear(2)])
    assert axis.named.effects == ("gear_elasticity",)
    assert axis.named.values["gear_elasticity"]["stiffness"] == pytest.approx(2.0e4,
                                                                            rel=0.1)
    assert max(axis.named.held_out.values()) < 0.3


def test_a_late_link_channel_is_a_delay_not_a_gear():
    (axis,) = CompareTwist([_LateLinkChannel(0)], [_LateLinkChannel(1)])
    assert axis.named.effects == ("link_channel_delay",)
    assert axis.named.values["link_channel_delay"]["delay"] == pytest.approx(0.003,
                                                                           abs=2e-4)
    assert max(axis.named.held_out.values()) < 0.1


def test_a_play_between_the_teeth_is_named_with_its_width():
    (axis,) = CompareTwist([_Play(0)], [_Play(1), _Play(2)])
    assert axis.named.effects == ("gear_backlash",)
    assert axis.named.values["gear_backlash"]["width"] == pytest.approx(0.002, rel=0.15)


def test_an_axis_whose_link_encoder_does_not_move_is_not_observable():
    log = _ElasticGear(0)
    still = log._replace(q_link=np.zeros_like(log.q_link))
    (axis,) = CompareTwist([still], [_ElasticGear(1)])
    assert not axis.observable and axis.named is None


def test_a_file_that_is_not_a_recording_is_refused_naming_it(tmp_path):
    import scipy.io
    path = tmp_path / "other.mat"
    scipy.io.savemat(path, dict(rec=dict(time_cont=np.arange(10.0))))
    with pytest.raises(InputError, match=r"other.mat: 'rec' lacks \['act_pos_mot_deg'"):
        ReadKr300(path)
    with pytest.raises(InputError, match="the twist comparison needs"):
        CompareTwist([], [_ElasticGear(1)])


def test_kr300_twist_is_a_late_link_channel_and_the_gear_stiffness_of_the_paper():
    if not KR300.exists():
        pytest.skip(f"{KR300} is not here (the shared data folder is missing)")
    import scipy.io
    logs = [ReadKr300(KR300 / f"rec_FF_{run}_08ms.mat") for run in "ABC"]
    para = scipy.io.loadmat(KR300 / "rec_FF_A_08ms.mat", squeeze_me=True,
                            struct_as_record=False)["para"]
    axes = CompareTwist(logs[:1], logs[1:])
    # axes 4–6 have no link-side encoder: nothing to compare, nothing named
    assert [a.observable for a in axes] == [True] * 3 + [False] * 3
    for axis in axes[:3]:
        # the two channels are 3 ms apart on every axis: most of the twist
        assert "link_channel_delay" in axis.named.effects
        assert axis.named.values["link_channel_delay"]["delay"] == pytest.approx(
            0.003, abs=5e-4)
        assert max(axis.named.held_out.values()) < 0.2
        assert "gear_backlash" not in axis.named.effects
        elastic = axis.named.values.get("gear_elasticity")
        if elastic is not None:  # within 2× the paper's c_rad (N·m/rad)
            assert 0.5 < elastic["stiffness"] / para.c_rad_ff[axis.axis] < 2.0
