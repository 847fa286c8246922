"""Where a simulated loop's time goes, tick by tick: cProfile over a run,
self time per function in µs per controller tick, the largest first. Drake's
C++ (the plant's dynamics, the integrator, the framework's port and cache
bookkeeping) is the self time of the Python call that entered it (the
Simulator's AdvanceTo); everything else is a Python callback of a system or
what such a callback calls."""

import cProfile
import pstats
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _Name(key) -> str:
    file, line, function = key
    path = Path(file)
    if path.is_relative_to(ROOT):
        return f"{path.relative_to(ROOT)}:{line} {function}"
    if file == "~":  # a builtin or a method of an extension module
        return function.strip("<>")
    return f"{path.parent.name}/{path.name}:{line} {function}"


def TickProfile(run, ticks: int, top: int = 8) -> list[str]:
    """Lines naming the `top` functions by self time during `run()`, each in µs
    per tick (`ticks`: how many controller ticks `run` simulates) and as a share
    of the whole, and the total."""
    profile = cProfile.Profile()
    profile.enable()
    run()
    profile.disable()
    stats = pstats.Stats(profile).stats  # key → (calls, primitive, self, cumulative, …)
    total = sum(entry[2] for entry in stats.values())
    rows = sorted(stats.items(), key=lambda item: -item[1][2])[:top]
    lines = [f"  {1e6 * total / ticks:8.1f} µs per tick in all (under cProfile)"]
    for key, (calls, _, own, _, _) in rows:
        lines.append(f"  {1e6 * own / ticks:8.1f} µs {100 * own / total:5.1f} %  "
                     f"{calls / ticks:5.1f} calls/tick  {_Name(key)}")
    return lines
