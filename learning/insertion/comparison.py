"""Two `drakeloop insertion eval` runs over the same draws, compared episode by
episode: where each succeeds, and whether the candidate's peak force is lower
than the baseline's by more than chance, with the paired tests such a claim
needs. What `drakeloop insertion compare` runs.

The tests are scipy.stats' (`wilcoxon`, `binomtest`, the t quantile); the
pairing and the checks that both runs drew the same episodes are ours.
"""

from pathlib import Path

import numpy as np
import pandas as pd
from scipy import stats

from drakeloop.errors import InputError
from drakeloop.learning.insertion.evaluation import OUTCOMES

NEEDED = ("episode", "success", "time", "peak_force")
RELATIVE_TOLERANCE = 1e-9  # a drawn value that differs by more is another draw


def ReadEpisodes(folder) -> pd.DataFrame:
    """`folder`/episodes.csv of an `insertion eval` run (complete or partial),
    its columns checked.

    Raises:
        InputError: no such file, a column of `NEEDED` missing, a success that
            is not true or false, a peak force that is not a finite number.
    """
    file = Path(folder) / "episodes.csv"
    if not file.is_file():
        raise InputError(f"{file} does not exist: give a folder of "
                         "'drakeloop insertion eval'")
    try:
        table = pd.read_csv(file)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as e:
        raise InputError(f"{file}: not a table ({e})") from None
    for column in NEEDED:
        if column not in table:
            raise InputError(f"{file}: no column '{column}'")
    if table.success.dtype != bool:
        raise InputError(f"{file}: column 'success' must hold True or False")
    peak = pd.to_numeric(table.peak_force, errors="coerce")
    if not np.all(np.isfinite(peak)):
        row = int(np.flatnonzero(~np.isfinite(peak))[0])
        raise InputError(f"{file}: column 'peak_force', episode "
                         f"{table.episode[row]}: not a finite number "
                         f"({table.peak_force[row]!r})")
    if table.episode.duplicated().any():
        raise InputError(f"{file}: column 'episode': episode "
                         f"{table.episode[table.episode.duplicated()].iloc[0]} twice")
    return table.set_index("episode", drop=False).sort_index()


def PairEpisodes(baseline: pd.DataFrame, candidate: pd.DataFrame,
                 names=("baseline", "candidate")):
    """The episodes both tables hold, (baseline rows, candidate rows), in
    episode order, once every drawn value (each column that is not an outcome)
    agrees between them.

    Raises:
        InputError: no episode in common, a drawn column in one table only, or
            a drawn value that differs (named with its episode and both values).
    """
    common = baseline.index.intersection(candidate.index)
    if common.empty:
        raise InputError(f"{names[0]} and {names[1]} have no episode in common")
    outcome = {"episode", *OUTCOMES}
    drawn = [c for c in baseline.columns if c not in outcome]
    for table, other, name in ((candidate, baseline, names[1]),
                               (baseline, candidate, names[0])):
        extra = [c for c in table.columns if c not in outcome and c not in other]
        if extra:
            raise InputError(f"{name}: column '{extra[0]}' is drawn there and not in "
                             "the other run: not the same draws")
    b, c = baseline.loc[common], candidate.loc[common]
    for column in drawn:
        x, y = b[column].to_numpy(), c[column].to_numpy()
        try:
            x, y = x.astype(float), y.astype(float)
            same = np.isclose(x, y, rtol=RELATIVE_TOLERANCE, atol=0.0) | (
                np.isnan(x) & np.isnan(y))
        except (TypeError, ValueError):  # a column of text: equal as written
            same = x == y
        if not same.all():
            i = int(np.flatnonzero(~same)[0])
            shown = [f"{v:.9g}" if isinstance(v, float) else repr(v) for v in (x[i], y[i])]
            raise InputError(
                f"column '{column}', episode {common[i]}: {shown[0]} in {names[0]}, "
                f"{shown[1]} in {names[1]}: not the same draws (run both with the "
                "same --scenario, --seed, --friction and --stiffness-scale)")
    return b, c


def ComparePeakForces(baseline: pd.DataFrame, candidate: pd.DataFrame) -> dict:
    """Success and peak force of two paired tables (`PairEpisodes`):

    - success: each run's count, the episodes only one of them succeeds in,
      and McNemar's exact test on those (a binomial test);
    - peak force (N): each run's median, 99th percentile and largest; the
      candidate's minus the baseline's per episode: median, mean with its 95 %
      t interval, how often lower, higher or equal; the signed-rank test
      (Wilcoxon, equal episodes left out) and the sign test, both two-sided;
    - insertion time (s), over the episodes both succeed in: each median and
      the median of the differences.
    """
    n = len(baseline)
    b_ok, c_ok = baseline.success.to_numpy(bool), candidate.success.to_numpy(bool)
    only_b, only_c = int(np.sum(b_ok & ~c_ok)), int(np.sum(c_ok & ~b_ok))
    d = candidate.peak_force.to_numpy(float) - baseline.peak_force.to_numpy(float)
    lower, higher = int(np.sum(d < 0)), int(np.sum(d > 0))
    mean = float(np.mean(d))
    half = (float(stats.t.ppf(0.975, n - 1) * np.std(d, ddof=1) / np.sqrt(n))
            if n > 1 else float("inf"))
    both = b_ok & c_ok
    time_b, time_c = (t.time.to_numpy(float)[both] for t in (baseline, candidate))
    medians = ([float(np.median(x)) for x in (time_b, time_c, time_c - time_b)]
               if both.any() else [None] * 3)

    def Spread(table):
        peak = table.peak_force.to_numpy(float)
        return dict(median=float(np.median(peak)),
                    p99=float(np.percentile(peak, 99)), largest=float(np.max(peak)))

    return dict(
        episodes=n,
        success=dict(
            baseline=int(b_ok.sum()), candidate=int(c_ok.sum()),
            only_baseline=only_b, only_candidate=only_c,
            mcnemar_p=float(stats.binomtest(only_b, only_b + only_c).pvalue)
            if only_b + only_c else 1.0),
        peak_force=dict(
            baseline=Spread(baseline), candidate=Spread(candidate),
            difference=dict(
                median=float(np.median(d)), mean=mean,
                mean_interval=[mean - half, mean + half],
                lower=lower, higher=higher, equal=n - lower - higher,
                wilcoxon_p=float(stats.wilcoxon(d[d != 0]).pvalue)
                if lower + higher else 1.0,
                sign_p=float(stats.binomtest(lower, lower + higher).pvalue)
                if lower + higher else 1.0)),
        time=dict(both_succeeded=int(both.sum()), **dict(zip(
            ("baseline_median", "candidate_median", "difference_median"), medians))))


def ComparisonLines(result: dict) -> list:
    """`ComparePeakForces`' result as the lines `drakeloop insertion compare`
    prints: successes with McNemar's test, each run's peaks, the paired
    difference with its tests, and the insertion times where both are in."""
    success, peak = result["success"], result["peak_force"]
    d = peak["difference"]
    lines = [
        f"{result['episodes']} episodes over the same draws; in: baseline "
        f"{success['baseline']}, candidate {success['candidate']} (only the "
        f"baseline {success['only_baseline']}, only the candidate "
        f"{success['only_candidate']}; McNemar p = {success['mcnemar_p']:.3g})"]
    for name in ("baseline", "candidate"):
        spread = peak[name]
        lines.append(f"peak force, {name}: median {spread['median']:.1f} N, 99th "
                     f"percentile {spread['p99']:.1f} N, largest {spread['largest']:.1f} N")
    lines.append(
        f"candidate − baseline per episode: median {d['median']:+.2f} N, mean "
        f"{d['mean']:+.2f} N (95 % interval {d['mean_interval'][0]:+.2f} to "
        f"{d['mean_interval'][1]:+.2f}), lower in {d['lower']} of "
        f"{result['episodes']}; signed-rank p = {d['wilcoxon_p']:.3g}, sign test "
        f"p = {d['sign_p']:.3g}")
    time = result["time"]
    if time["both_succeeded"]:
        lines.append(
            f"insertion time where both are in ({time['both_succeeded']}): median "
            f"{time['baseline_median']:.2f} s and {time['candidate_median']:.2f} s, "
            f"the difference's median {time['difference_median']:+.2f} s")
    return lines


def PlotComparison(baseline, candidate, path) -> None:
    """The candidate's peak force against the baseline's, one dot per episode
    (green where both succeed), and the differences' histogram."""
    import matplotlib.pyplot as plt
    x, y = baseline.peak_force.to_numpy(float), candidate.peak_force.to_numpy(float)
    both = baseline.success.to_numpy(bool) & candidate.success.to_numpy(bool)
    figure, (scatter, histogram) = plt.subplots(1, 2, figsize=(11, 4.5))
    scatter.scatter(x[both], y[both], s=8, color="tab:green", label="both in")
    scatter.scatter(x[~both], y[~both], s=12, color="tab:red",
                    label="one or both not in")
    span = [min(x.min(), y.min()), max(x.max(), y.max())]
    scatter.plot(span, span, "k--", lw=0.8, label="equal")
    scatter.set(xlabel="baseline's peak force (N)", ylabel="candidate's peak force (N)",
                aspect="equal", title="peak force, episode by episode")
    scatter.legend(fontsize=8)
    d = y - x
    histogram.hist(d, bins=min(50, max(10, len(d) // 10)), color="tab:blue")
    histogram.axvline(np.median(d), color="k", lw=1.0,
                      label=f"median {np.median(d):+.2f} N")
    histogram.axvline(0.0, color="k", ls=":", lw=0.8)
    histogram.set(xlabel="candidate − baseline (N)", ylabel="episodes",
                  title=f"the candidate lower in {int(np.sum(d < 0))} of {len(d)}")
    histogram.legend(fontsize=8)
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)
