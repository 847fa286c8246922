"""Every fast-path cost ratio in one run, with where each loop's time goes.

Runs, one after the other in this process, the four cost benchmarks (each
prints its own measurements as it goes):
  - `impedance_loop_cost`: the fused impedance loop against the plant and servo
    fed the same commands, in steady contact (target ≤ 1.2×);
  - `qp_controller_cost`: the compiled QP controller step against the bare
    warm-started proxsuite solve of the same QPs (≤ 1.2×);
  - `actuator_net_cost`: arm6 with net actuators against ideal ones (≤ 1.2×),
    with a briefly trained net of the seed's architecture unless `--model`
    names a saved one (the cost of a sample does not depend on the weights);
  - `tuning_cost`: a tuning batch of 8 on 2 local workers against 1 (≥ 1.8×),
    and Ray against the local pool (≤ 1.1×);
then a summary: each ratio from the fastest rounds and the median round, its
verdict, and the top entries of its profile. About 15 min on this 2-core
machine; run it beside nothing else.

    .venv/bin/python benchmarks/fast_paths.py [--model FOLDER] [--top 5]
"""

import argparse
import time

import actuator_net_cost
import impedance_loop_cost
import qp_controller_cost
import tuning_cost


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--model", help="a saved actuator net's folder "
                        "(default: train the seed's network briefly)")
    parser.add_argument("--top", type=int, default=5,
                        help="profile entries per ratio in the summary")
    args = parser.parse_args()
    ratios, walls = [], {}
    for name, measure in (
            ("impedance loop", impedance_loop_cost.main),
            ("QP step", qp_controller_cost.main),
            ("actuator net", lambda: actuator_net_cost.main(
                ["--model", args.model] if args.model else ["--quick"])),
            ("tuning", tuning_cost.main)):
        print(f"\n=== {name} ===", flush=True)
        start = time.perf_counter()
        ratios += measure()
        walls[name] = time.perf_counter() - start
    print("\n=== summary ===")
    print("wall: " + ", ".join(f"{name} {wall:.0f} s" for name, wall in walls.items()))
    for ratio in ratios:
        print(ratio.Line())
        # the profile's first line is its total; the entries follow, largest first
        print("\n".join(ratio.profile[:1 + args.top]))


if __name__ == "__main__":
    main()
