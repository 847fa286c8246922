"""The actuator net on the HEJ-90 bench (a hard case; no bar is set).

Trains on the first 80 % of the position chirp (PLC) and multisine (PMS) files
and prints the validation RMS on their last 20 % for the seed's network and for a
longer history, against the best-fit linear PD and the torque spread.

    .venv/bin/python benchmarks/actuator_net_hej90.py
"""

from pathlib import Path

from drakeloop.assets import FindAsset
from drakeloop.learning.actuator_net.data import SeriesFromLog
from drakeloop.learning.actuator_net.train import (
    Evaluate,
    FitLinearPd,
    Train,
    TrainSettings,
)
from drakeloop.logs import ReadLog

DATA = Path(__file__).resolve().parents[1] / ".." / "shared" / "data" / "hej90_actuator"
FILES = ("PLC_0.25-25_exp.csv", "PMS42_0.25-25_1.4xlim_exp.csv")


def main():
    sidecar = FindAsset("sidecars/hej90_actuator.yaml")
    series = [SeriesFromLog(ReadLog(DATA / name, sidecar)) for name in FILES]
    for label, history in (("seed's network (0, 10, 20 ms)", (0.0, 0.01, 0.02)),
                           ("longer history (0–80 ms)",
                            (0.0, 0.005, 0.01, 0.02, 0.04, 0.08))):
        settings = TrainSettings(history=history)
        model = Train(series, settings)
        linear = FitLinearPd(series, settings)
        print(f"{label}: validation RMS {model.validation_rms:.1f} N·m")
        for name, s in zip(FILES, series):
            tail = s.Slice(int(len(s.t) * 0.8), None)
            rms = Evaluate(model, tail, linear_pd=linear).rms
            print(f"  {name}: net {rms['net']:.1f}, best-fit linear PD "
                  f"{rms['linear_pd']:.1f}, torque spread {rms['torque_std']:.1f} "
                  f"N·m; net / linear PD = {rms['net'] / rms['linear_pd']:.2f}")


if __name__ == "__main__":
    main()
