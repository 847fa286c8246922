"""The executor's Ray start: without an address, a local instance of its own."""

import pytest

from drakeloop.optimisation import executor as dut


def test_without_an_address_ray_starts_a_local_instance_of_its_own(monkeypatch):
    """Ray's bare `ray.init()` attaches to the cluster this machine last
    started (someone else's, or a dead one's record); "local" never does."""
    ray = pytest.importorskip("ray")
    calls = []
    monkeypatch.setattr(ray, "is_initialized", lambda: False)
    monkeypatch.setattr(ray, "init", lambda **options: calls.append(options))
    dut.StartRay(None, 2)
    dut.StartRay("10.0.0.7:6379", 2)
    assert (calls[0]["address"], calls[0]["num_cpus"]) == ("local", 2)
    assert (calls[1]["address"], calls[1]["num_cpus"]) == ("10.0.0.7:6379", None)
