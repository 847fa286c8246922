"""What the gap analysis of the EMPS log costs, in replays of that log.

Prints, measured in this one run: the wall time of one closed-loop replay of
DATA_EMPS.mat (24.8 s at 1 kHz), of the whole `drakeloop gap` analysis in inverse
and in replay mode, each with 1 and 2 workers, and their ratios; and the KUKA
LWR4+ inverse analysis with 1 and 2 workers. The target of the issue: the EMPS
analysis costs at most 50 replays.

    .venv/bin/python benchmarks/gap_emps_cost.py
"""

import time
from pathlib import Path

from drakeloop.assets import FindAsset
from drakeloop.diagrams.scenario import LoadSetup
from drakeloop.logs import ReadLog
from drakeloop.optimisation.gap.replay import Replayer
from drakeloop.optimisation.gap.workflow import GapSettings, RunGap

DATA = Path(__file__).resolve().parents[1] / ".." / "shared" / "data" / "emps"


def _Time(fn, repeats=1):
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - start)
    return best


def main():
    scenario = LoadSetup(FindAsset("scenarios/emps.yaml"))
    log = ReadLog(DATA / "DATA_EMPS.mat", FindAsset("sidecars/emps.yaml"))
    replayer = Replayer(scenario, log, [])
    replay = _Time(lambda: replayer.Run({}), repeats=3)
    print(f"one replay of DATA_EMPS.mat: {replay:.2f} s")
    rows = []
    for mode in ("inverse", "replay"):
        for workers in (1, 2):
            settings = GapSettings(mode=mode, workers=workers)
            seconds = _Time(lambda settings=settings: RunGap(scenario, log, settings))
            rows.append((mode, workers, seconds))
            print(f"analysis, {mode:7s} mode, {workers} worker(s): {seconds:6.2f} s "
                  f"= {seconds / replay:5.1f} replays")
    for mode in ("inverse", "replay"):
        one, two = [s for m, w, s in rows if m == mode]
        print(f"{mode} mode: 1 worker / 2 workers = {one / two:.2f}")
    # Where parallel candidate fits pay: seven joints, 70 candidates a round.
    kuka = LoadSetup(FindAsset("scenarios/kuka_lwr4.yaml"))
    sidecar = FindAsset("sidecars/kuka_lwr4.yaml")
    logs = [ReadLog(DATA.parent / "kuka_lwr4" / f"measurements_{i}.npz", sidecar)
            for i in (1, 2)]
    one, two = [_Time(lambda w=w: RunGap(kuka, logs, GapSettings(workers=w)))
                for w in (1, 2)]
    print(f"KUKA LWR4+ inverse analysis: {one:.1f} s with 1 worker, {two:.1f} s "
          f"with 2: ratio {one / two:.2f}")


if __name__ == "__main__":
    main()
