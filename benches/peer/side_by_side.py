"""`slungwheel solve` (the whole process, files written) against pymoo's
NSGA-II optimisation alone (imports excluded), timed side by side in one
run, alternating, so that both see the same machine load.

    python3 benches/peer/side_by_side.py problems/container-8x8x20.toml \
        --binary target/release/slungwheel --rounds 30 --out /dev/shm/slungwheel-peer

prints each side's median and quartiles and the ratio of the medians,
and the same for `slungwheel --version` (starting the process and
nothing else): no run of any solver process can beat that ratio.
NSGA-II is run exactly as nsga2.py runs it (population 100, 50
generations, seed 1, margins on a 41 x 9 envelope grid).
"""

import argparse
import statistics
import subprocess
import time
from pathlib import Path

from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.config import Config
from pymoo.optimize import minimize

import nsga2
import physics


def quartiles(times):
    q = statistics.quantiles(times, n=4)
    return f"median {statistics.median(times) * 1e3:8.2f} ms  (quartiles {q[0] * 1e3:.2f} … {q[2] * 1e3:.2f})"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("problem", type=Path)
    parser.add_argument("--binary", type=Path, default=Path("target/release/slungwheel"))
    parser.add_argument("--rounds", type=int, default=30)
    parser.add_argument("--out", type=Path, default=Path("/dev/shm/slungwheel-peer"))
    args = parser.parse_args()

    Config.warnings["not_compiled"] = False
    p = physics.read_problem(args.problem)
    solve = [str(args.binary), "solve", str(args.problem), "--quiet", "--out", str(args.out)]
    start_only = [str(args.binary), "--version"]
    ours, theirs, floor = [], [], []
    for _ in range(args.rounds + 1):
        started = time.perf_counter()
        subprocess.run(solve, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        ours.append(time.perf_counter() - started)
        started = time.perf_counter()
        subprocess.run(start_only, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        floor.append(time.perf_counter() - started)
        started = time.perf_counter()
        minimize(nsga2.Sizing(p), NSGA2(pop_size=100), ("n_gen", 50), seed=1, verbose=False)
        theirs.append(time.perf_counter() - started)
    # The first round warms the caches of both.
    ours, theirs, floor = ours[1:], theirs[1:], floor[1:]
    print(f"{'slungwheel solve (whole process):':36}{quartiles(ours)}")
    print(f"{'slungwheel --version (start only):':36}{quartiles(floor)}")
    print(f"{'NSGA-II optimisation alone:':36}{quartiles(theirs)}")
    print(f"ratio of medians: {statistics.median(theirs) / statistics.median(ours):.0f}x")
    print(f"ratio against starting the process only: {statistics.median(theirs) / statistics.median(floor):.0f}x")


if __name__ == "__main__":
    main()
