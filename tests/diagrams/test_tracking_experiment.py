"""Free-space tracking of a toppra-timed path by both controllers, and the
comparison report built on it."""

import json

import numpy as np
import pytest

from drakeloop.cli import main
from drakeloop.diagrams.contact.contact_station import ContactStation
from drakeloop.diagrams.contact.tracking_experiment import OFFSETS, RunTracking


@pytest.fixture(scope="module", params=["impedance", "qp"])
def run(request):
    return request.param, RunTracking(ContactStation(), request.param)


def test_tracking_error_is_within_its_bound(run):
    """Bounds: the QP commands the task acceleration through the arm's own
    dynamics, so only the impedance law's lag remains (measured 1.4 mm RMS);
    the velocity-controlled impedance loop integrates a force error into a
    velocity and lags more (measured 5.9 mm). Each must stay within 1.5× that."""
    name, result = run
    bound = dict(impedance=9e-3, qp=2.2e-3)[name]
    assert result.rmse < bound
    # and it ends where the path does: the last waypoint, to within 2 mm
    log = result.log
    end = log[["tcp_x", "tcp_y", "tcp_z"]].iloc[-1].to_numpy()
    start = log[["ref_x", "ref_y", "ref_z"]].iloc[0].to_numpy()
    np.testing.assert_allclose(end, start + OFFSETS[-1], atol=2e-3)


def test_the_path_respects_the_timing_limits(run):
    _, result = run
    assert max(result.path.worst.values()) <= 1.01


def test_compare_cli_writes_the_table_and_plots(tmp_path):
    out = tmp_path / "compare"
    assert main(["compare", "contact-1d", "--duration", "3", "--out", str(out)]) == 0
    rows = json.loads((out / "comparison.json").read_text())
    assert set(rows) == {"impedance", "qp", "velocity_ik"}
    assert set(rows.pop("velocity_ik")) == {"pseudo_inverse", "qp", "drake_diff_ik"}
    for row in rows.values():
        assert row["peak_force"] > 10.0 and row["tracking_rmse"] > 0.0
    assert rows["qp"]["fallbacks"] == 0 and "solve_time_median" not in rows["impedance"]
    table = (out / "comparison.md").read_text()
    assert "tracking RMSE (mm)" in table and "QP solve p95 (µs)" in table
    assert "drake_diff_ik" in table
    for png in ("contact_force.png", "tracking.png"):
        assert (out / png).stat().st_size > 10_000
