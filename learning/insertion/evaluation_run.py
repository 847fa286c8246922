"""One call that evaluates a policy (or the nominal insertion) on randomised
insertion episodes, as `drakeloop insertion eval` does: every draw checked
first, the episodes run on the chosen executor (kept in `episodes.csv` and
`logs/` as they finish, resumable), then `summary.json`, `episodes.png` and the
Meshcat recordings of the first success and the first failure
(`success.html`, `failure.html`). The folder's `status.json` says "partial"
until the last of them is written."""

import json
from collections.abc import Callable
from pathlib import Path

import pandas as pd

from drakeloop.learning.insertion.evaluation import (
    ConfigureWorker,
    EvaluateEpisode,
    EvaluationRecord,
    EvaluationSetups,
    KeepEpisode,
    RunEpisode,
    StartEvaluation,
)
from drakeloop.learning.insertion.plots import PlotEpisodes
from drakeloop.optimisation.executor import MakeBackendExecutor
from drakeloop.run_status import MarkRun


def EvaluateInsertion(scenario, policy: str, out: Path, episodes: int, seed: int = 0, *,
                      randomise: bool = True, stiffness_scale=None, friction=None,
                      resume: bool = False, backend: str = "local", workers: int = 1,
                      address: str | None = None, recordings: bool = True,
                      on_start: Callable[[int], None] = lambda done: None,
                      on_episode: Callable[[], None] = lambda: None) -> dict:
    """Runs `episodes` episodes of `policy` ("nominal" or a policy folder) on
    the insertion `scenario`, draws seeded by `seed`; writes into `out` (which
    the caller has checked may be written) and returns the summary (success
    rate, median insertion time in s, peak forces in N). `on_start` gets the
    number of episodes already done (on `resume`), `on_episode` is called after
    each one finishes."""
    # a folder that is no policy is refused here; a serial executor's initializer
    # then finds it loaded
    loaded = ConfigureWorker(policy)
    # every draw checked before the first episode runs
    setups = EvaluationSetups(scenario, episodes, seed, randomise=randomise,
                              stiffness_scale=stiffness_scale, friction=friction)
    record = EvaluationRecord(scenario, policy, seed, randomise=randomise,
                              stiffness_scale=stiffness_scale, friction=friction)
    # before the folder is made: a backend that cannot start leaves nothing
    executor = MakeBackendExecutor(backend, workers, address=address,
                                   initializer=ConfigureWorker, initargs=(policy,))
    try:
        finished = StartEvaluation(out, record, setups, resume)
    except BaseException:
        executor.close()
        raise
    on_start(len(finished))
    MarkRun(out, "partial", episodes=len(finished))
    left = [e for e in range(episodes) if e not in finished]

    def Finished(index, result):
        row, log = result
        episode = left[index]
        KeepEpisode(out, finished, episode, dict(episode=episode, **row, **setups[episode][1]),
                    log)
        MarkRun(out, "partial", episodes=len(finished))
        on_episode()
    try:
        executor.map(EvaluateEpisode, [setups[e][0] for e in left], on_result=Finished)
    finally:
        executor.close()
    rows = [finished[e][0] for e in range(episodes)]
    paths = [(setups[e][0], rows[e], finished[e][1]) for e in range(episodes)]
    summary = Summary(pd.DataFrame(rows), policy, loaded.variable_impedance,
                      force_window=setups[0][0].force_window)
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    PlotEpisodes(paths, out / "episodes.png")
    if recordings:
        _Record(paths, loaded, out)
    MarkRun(out, "complete", episodes=len(rows))
    return summary


def Summary(table: pd.DataFrame, policy: str, variable_impedance: bool,
            force_window: float) -> dict:
    """The episodes' success rate, median insertion time (s, over successes)
    and peak forces (N: median, 99th percentile, largest, each over
    `force_window` s; and at one plant step)."""
    succeeded = table[table.success]
    summary = dict(
        policy=policy, episodes=len(table), successes=int(table.success.sum()),
        success_rate=float(table.success.mean()),
        time_median=float(succeeded.time.median()) if len(succeeded) else None,
        peak_force_median=float(table.peak_force.median()),
        peak_force_p99=float(table.peak_force.quantile(0.99)),
        peak_force_max=float(table.peak_force.max()),
        step_peak_force_median=float(table.step_peak_force.median()),
        force_window=force_window, variable_impedance=variable_impedance)
    if variable_impedance:  # each episode's mean factor, the median over them
        summary["stiffness_scale_median"] = [
            float(table[f"stiffness_scale_{axis}"].median()) for axis in "xyz"]
    return summary


def SummaryLine(summary: dict) -> str:
    """The summary in one line, as `insertion eval` prints it."""
    time = (f", insertion time median {summary['time_median']:.2f} s"
            if summary["time_median"] is not None else "")
    return (f"{summary['policy']}: {summary['successes']} of {summary['episodes']} "
            f"episodes in ({100 * summary['success_rate']:.0f} %){time}, peak force "
            f"median {summary['peak_force_median']:.1f} N, 99th percentile "
            f"{summary['peak_force_p99']:.1f} N, largest {summary['peak_force_max']:.1f} N "
            f"(over {summary['force_window'] * 1e3:g} ms; at one plant step median "
            f"{summary['step_peak_force_median']:.1f} N)")


def _Record(paths, policy, out):
    """success.html and failure.html: the first episode of each, run again with
    Meshcat (self-contained recordings; a browser opens them)."""
    from pydrake.geometry import Meshcat, MeshcatParams

    for name, wanted in (("success", True), ("failure", False)):
        setup = next((setup for setup, row, _ in paths if row["success"] == wanted),
                     None)
        if setup is None:
            continue
        meshcat = Meshcat(MeshcatParams(host="localhost"))
        RunEpisode(setup, policy, meshcat)
        (out / f"{name}.html").write_text(meshcat.StaticHtml())
