"""The sizing problem of a slungwheel problem file, solved by pymoo's NSGA-II
as a peer to compare `slungwheel solve` with (benches/peer/README.md).

Variables: weight fraction w, radius r, spin w1 in [0, v_tip / r_lo].
Objectives: W1 = w W and E = 1/2 kp m1 r^2 w1^2, both minimised.
Constraints: each mode's eta at least its hurwitz requirement at every
point of a 41 x 9 envelope grid (D/W x cable length), and w1 r <= v_tip.

    python3 benches/peer/nsga2.py problems/container-8x8x20.toml

prints the wall time of the whole run, imports included, and writes the
feasible non-dominated points of the last population as CSV (default
out/<problem stem>/nsga2.csv).
"""

import time

STARTED = time.perf_counter()

import argparse  # noqa: E402  (imports are part of the timed run)
import csv  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
from pymoo.algorithms.moo.nsga2 import NSGA2  # noqa: E402
from pymoo.config import Config  # noqa: E402
from pymoo.core.problem import Problem  # noqa: E402
from pymoo.optimize import minimize  # noqa: E402

import physics  # noqa: E402

IMPORTED = time.perf_counter()

# The grid the constraints are imposed on: 41 D/W values x 9 cable lengths.
GRID = (41, 9)
COLUMNS = [
    "wheel_weight",
    "wheel_fraction",
    "radius",
    "spin_rate",
    "tip_speed",
    "spin_energy",
    "lateral_margin",
    "longitudinal_margin",
]


class Sizing(Problem):
    """Both objectives and all constraints of a whole population at once."""

    def __init__(self, p):
        self.p = p
        super().__init__(
            n_var=3,
            n_obj=2,
            n_ieq_constr=3,
            xl=np.array([p.weight_fraction[0], p.radius[0], 0.0]),
            xu=np.array([p.weight_fraction[1], p.radius[1], p.max_tip_speed / p.radius[0]]),
        )

    def _evaluate(self, x, out, *args, **kwargs):
        p = self.p
        fraction, radius, spin = x[:, 0], x[:, 1], x[:, 2]
        lateral, longitudinal = physics.worst_margins(p, fraction, radius, spin, *GRID)
        out["F"] = np.column_stack([fraction * p.weight, physics.spin_energy(p, fraction, radius, spin)])
        # pymoo's convention: feasible where G <= 0.
        out["G"] = np.column_stack(
            [
                p.lateral_min - lateral,
                p.longitudinal_min - longitudinal,
                spin * radius / p.max_tip_speed - 1.0,
            ]
        )


def front_rows(p, x):
    """The CSV rows of designs x (n x 3), lightest wheel first."""
    fraction, radius, spin = x[:, 0], x[:, 1], x[:, 2]
    lateral, longitudinal = physics.worst_margins(p, fraction, radius, spin, *GRID)
    rows = zip(
        fraction * p.weight,
        fraction,
        radius,
        spin,
        spin * radius,
        physics.spin_energy(p, fraction, radius, spin),
        lateral,
        longitudinal,
    )
    return sorted((tuple(float(v) for v in row) for row in rows), key=lambda row: row[0])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("problem", type=Path, help="a slungwheel problem file (TOML)")
    parser.add_argument("--out", type=Path, help="CSV to write [default: out/<problem stem>/nsga2.csv]")
    parser.add_argument("--population", type=int, default=100)
    parser.add_argument("--generations", type=int, default=50)
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()

    p = physics.read_problem(args.problem)
    Config.warnings["not_compiled"] = False
    result = minimize(
        Sizing(p),
        NSGA2(pop_size=args.population),
        ("n_gen", args.generations),
        seed=args.seed,
        verbose=False,
    )
    # result.X holds the feasible non-dominated designs of the last
    # population, or None when no design there is feasible.
    x = np.empty((0, 3)) if result.X is None else np.atleast_2d(result.X)
    rows = front_rows(p, x)
    out = args.out or Path("out") / args.problem.stem / "nsga2.csv"
    out.parent.mkdir(parents=True, exist_ok=True)
    with open(out, "w", newline="") as f:
        writer = csv.writer(f)
        writer.writerow(COLUMNS)
        writer.writerows(rows)

    finished = time.perf_counter()
    print(
        f"NSGA-II: {result.algorithm.evaluator.n_eval} evaluations on a {GRID[0]}x{GRID[1]} grid, "
        f"{len(rows)} feasible non-dominated points, wrote {out}"
    )
    print(
        f"wall time {finished - STARTED:.3f} s "
        f"(imports {IMPORTED - STARTED:.3f} s, optimisation {finished - IMPORTED:.3f} s)"
    )


if __name__ == "__main__":
    main()
