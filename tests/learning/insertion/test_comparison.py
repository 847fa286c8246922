"""`insertion compare`: two eval tables paired by episode, the statistics
against values worked out by hand."""

import json

import numpy as np
import pandas as pd
import pytest

from drakeloop.cli import main
from drakeloop.errors import InputError
from drakeloop.learning.insertion.comparison import (
    ComparePeakForces,
    PairEpisodes,
    ReadEpisodes,
)
from drakeloop.learning.insertion.evaluation import OUTCOMES, PolicyFunction, RunEpisode


def _Tables(tmp_path):
    """Ten episodes: the candidate 1, 2, …, 10 N under the baseline, out of the
    hole in episodes 3 and 7, 0.5 s slower where both are in."""
    i = np.arange(10)
    draws = {"hole.offset_x": 1e-4 * i, "fixture.friction": np.full(10, 0.15)}
    baseline = pd.DataFrame(dict(episode=i, success=True, time=5.0 + 0.1 * i,
                                 peak_force=50.0 + i, **draws))
    candidate = baseline.assign(peak_force=baseline.peak_force - (i + 1),
                                success=~np.isin(i, [3, 7]),
                                time=np.where(np.isin(i, [3, 7]), np.nan, 5.5 + 0.1 * i))
    for name, table in (("baseline", baseline), ("candidate", candidate)):
        (tmp_path / name).mkdir()
        table.to_csv(tmp_path / name / "episodes.csv", index=False)
    return tmp_path / "baseline", tmp_path / "candidate"


def test_the_statistics_are_the_hand_computed_ones(tmp_path):
    folders = _Tables(tmp_path)
    result = ComparePeakForces(*PairEpisodes(*map(ReadEpisodes, folders)))
    d = result["peak_force"]["difference"]
    assert d["median"] == pytest.approx(-5.5) and d["mean"] == pytest.approx(-5.5)
    # t(0.975, 9) = 2.2622; the std of 1…10 is √(55/6)
    half = 2.262157 * np.sqrt(55 / 6) / np.sqrt(10)
    assert d["mean_interval"] == pytest.approx([-5.5 - half, -5.5 + half], rel=1e-5)
    assert (d["lower"], d["higher"], d["equal"]) == (10, 0, 0)
    # all ten lower: the sign test's and the exact signed-rank test's two-sided
    # p are both 2 / 2^10
    assert d["sign_p"] == pytest.approx(2 / 1024)
    assert d["wilcoxon_p"] == pytest.approx(2 / 1024)
    assert result["peak_force"]["baseline"] == pytest.approx(
        dict(median=54.5, p99=58.91, largest=59.0))
    success = result["success"]
    assert (success["baseline"], success["candidate"]) == (10, 8)
    assert (success["only_baseline"], success["only_candidate"]) == (2, 0)
    assert success["mcnemar_p"] == pytest.approx(0.5)  # 2 of 2 discordant one way
    assert result["time"]["both_succeeded"] == 8
    assert result["time"]["difference_median"] == pytest.approx(0.5)


def test_a_partial_run_is_paired_on_the_episodes_both_hold(tmp_path):
    baseline, candidate = _Tables(tmp_path)
    table = pd.read_csv(candidate / "episodes.csv")
    table[table.episode < 6].to_csv(candidate / "episodes.csv", index=False)
    b, c = PairEpisodes(ReadEpisodes(baseline), ReadEpisodes(candidate))
    assert list(b.episode) == list(c.episode) == [0, 1, 2, 3, 4, 5]
    assert ComparePeakForces(b, c)["peak_force"]["difference"]["median"] == -3.5


def test_other_draws_are_refused_with_the_column_and_the_episode(tmp_path):
    baseline, candidate = _Tables(tmp_path)
    table = pd.read_csv(candidate / "episodes.csv")
    table.loc[4, "hole.offset_x"] += 1e-6
    table.to_csv(candidate / "episodes.csv", index=False)
    with pytest.raises(InputError, match="column 'hole.offset_x', episode 4"):
        PairEpisodes(ReadEpisodes(baseline), ReadEpisodes(candidate))


def test_an_episode_row_holds_only_outcomes_beside_its_draws():
    from drakeloop.diagrams.scenario import LoadScenario, WithOverrides
    setup = WithOverrides(LoadScenario("insertion").setup, {"duration": 0.5})
    row, _ = RunEpisode(setup, PolicyFunction("nominal"))
    assert set(row) <= set(OUTCOMES)


def test_the_cli_writes_the_comparison_and_its_plot(tmp_path, capsys):
    baseline, candidate = _Tables(tmp_path)
    out = tmp_path / "out"
    assert main(["insertion", "compare", "--baseline", str(baseline), "--candidate",
                 str(candidate), "--out", str(out)]) == 0
    result = json.loads((out / "comparison.json").read_text())
    assert result["episodes"] == 10 and result["unpaired_episodes"] == [0, 0]
    assert result["peak_force"]["difference"]["lower"] == 10
    assert (out / "comparison.png").stat().st_size > 10_000
    printed = capsys.readouterr().out
    assert "lower in 10 of 10" in printed and "median -5.50 N" in printed
    assert "where both are in (8)" in printed and "median +0.50 s" in printed


def test_a_text_column_must_agree_as_written(tmp_path):
    baseline, candidate = _Tables(tmp_path)
    for folder, text in ((baseline, "peg_a"), (candidate, "peg_b")):
        table = pd.read_csv(folder / "episodes.csv").assign(part=text)
        table.to_csv(folder / "episodes.csv", index=False)
    with pytest.raises(InputError, match="column 'part', episode 0: 'peg_a' in"):
        PairEpisodes(ReadEpisodes(baseline), ReadEpisodes(candidate))
