"""Compares slungwheel's front with NSGA-II's (benches/peer/README.md).

    python3 benches/peer/compare.py problems/container-8x8x20.toml

reads our front (default out/<stem>/front.csv) and NSGA-II's (default
out/<stem>/nsga2.csv). For each of our points it takes NSGA-II's energy at
the same wheel weight from its feasible non-dominated points: linearly
interpolated between the two that bracket it ("interpolated"), and the
best point no heavier than ours ("no heavier"); the gap is how much more
energy NSGA-II needs, in % of ours. Both fronts' designs are then checked
on a dense 201 x 101 envelope grid with the same eta, which also
cross-checks this numpy physics against the certificates slungwheel wrote.
"""

import argparse
import csv
import math
from pathlib import Path

import numpy as np

import physics

DENSE_GRID = (201, 101)
# Slack below a requirement that is rounding, not a violation.
ROUNDING = 1e-9


def read_csv(path):
    with open(path, newline="") as f:
        return [{k: float(v) for k, v in row.items()} for row in csv.DictReader(f)]


def non_dominated(rows):
    """Lightest first; each point needs less energy than every lighter one."""
    front = []
    for row in sorted(rows, key=lambda r: (r["wheel_weight"], r["spin_energy"])):
        if not front or row["spin_energy"] < front[-1]["spin_energy"]:
            front.append(row)
    return front


def peer_energy(front, weight):
    """(interpolated, no heavier) NSGA-II energy at `weight`; None where
    NSGA-II has no point that light (or none on both sides)."""
    k = sum(r["wheel_weight"] <= weight for r in front) - 1
    if k < 0:
        return None, None
    no_heavier = front[k]["spin_energy"]
    if k + 1 == len(front):
        # Heavier than every NSGA-II point: its heaviest is the nearest.
        return no_heavier, no_heavier
    (w0, e0), (w1, e1) = ((front[i]["wheel_weight"], front[i]["spin_energy"]) for i in (k, k + 1))
    return e0 + (e1 - e0) * (weight - w0) / (w1 - w0), no_heavier


def dense_check(p, rows):
    """Each design's worst (lateral, longitudinal) eta on the dense grid and
    whether it meets every constraint there."""
    x = np.array([[r["wheel_fraction"], r["radius"], r["spin_rate"]] for r in rows]).reshape(-1, 3)
    lateral, longitudinal = physics.worst_margins(p, x[:, 0], x[:, 1], x[:, 2], *DENSE_GRID)
    tip_ok = x[:, 2] * x[:, 1] <= p.max_tip_speed * (1 + ROUNDING)
    feasible = (lateral >= p.lateral_min - ROUNDING) & (longitudinal >= p.longitudinal_min - ROUNDING) & tip_ok
    return lateral, longitudinal, feasible


def percent(x):
    return "n/a" if x is None else f"{x:+.2f}%"


def summary(gaps):
    gaps = [g for g in gaps if g is not None]
    if not gaps:
        return "no point to compare"
    return f"median {np.median(gaps):+.2f}%, max {max(gaps):+.2f}%, min {min(gaps):+.2f}% over {len(gaps)} points"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("problem", type=Path, help="the problem file both fronts solve")
    parser.add_argument("--ours", type=Path, help="slungwheel's front.csv [default: out/<stem>/front.csv]")
    parser.add_argument("--peer", type=Path, help="NSGA-II's CSV [default: out/<stem>/nsga2.csv]")
    args = parser.parse_args()

    p = physics.read_problem(args.problem)
    folder = Path("out") / args.problem.stem
    ours = read_csv(args.ours or folder / "front.csv")
    peer_all = read_csv(args.peer or folder / "nsga2.csv")
    # NSGA-II's own notion of feasible: its 41 x 9 grid, as nsga2.py wrote.
    peer = non_dominated(
        r
        for r in peer_all
        if r["lateral_margin"] >= p.lateral_min
        and r["longitudinal_margin"] >= p.longitudinal_min
        and r["tip_speed"] <= p.max_tip_speed
    )

    print(f"{p.name}: {len(ours)} slungwheel points, {len(peer)} feasible non-dominated NSGA-II points")
    if peer:
        print(
            f"NSGA-II wheel weights {peer[0]['wheel_weight']:.2f} to {peer[-1]['wheel_weight']:.2f}; "
            f"slungwheel {ours[0]['wheel_weight']:.2f} to {ours[-1]['wheel_weight']:.2f}"
        )
    print(f"{'W1':>10} {'E ours':>14} {'E NSGA-II interp.':>18} {'gap':>9} {'E no heavier':>14} {'gap':>9}")
    interpolated_gaps, no_heavier_gaps, inside_gaps = [], [], []
    for row in ours:
        weight, energy = row["wheel_weight"], row["spin_energy"]
        interpolated, no_heavier = peer_energy(peer, weight)
        gaps = [None if e is None else 100 * (e / energy - 1) for e in (interpolated, no_heavier)]
        interpolated_gaps.append(gaps[0])
        no_heavier_gaps.append(gaps[1])
        if peer and weight <= peer[-1]["wheel_weight"]:
            inside_gaps.append(gaps[0])
        show = ["n/a" if e is None else f"{e:.6g}" for e in (interpolated, no_heavier)]
        print(f"{weight:10.2f} {energy:14.6g} {show[0]:>18} {percent(gaps[0]):>9} {show[1]:>14} {percent(gaps[1]):>9}")
    print(f"energy gap, interpolated: {summary(interpolated_gaps)}")
    print(f"energy gap, no heavier:   {summary(no_heavier_gaps)}")
    print(f"energy gap, interpolated within NSGA-II's weights: {summary(inside_gaps)}")
    missing = sum(g is None for g in interpolated_gaps)
    if missing:
        print(f"{missing} slungwheel points are lighter than every feasible NSGA-II point")

    grid = f"{DENSE_GRID[0]}x{DENSE_GRID[1]}"
    if peer:
        lateral, longitudinal, feasible = dense_check(p, peer)
        print(
            f"NSGA-II on the dense {grid} grid: {int(feasible.sum())}/{len(peer)} feasible; "
            f"worst lateral eta - required {np.min(lateral - p.lateral_min):+.3e}, "
            f"longitudinal {np.min(longitudinal - p.longitudinal_min):+.3e}"
        )
    lateral, longitudinal, feasible = dense_check(p, ours)
    # A certificate is the continuous worst case, so no grid can go below it.
    below = max(
        max(r["lateral_margin"] - lat, r["longitudinal_margin"] - lon)
        for r, lat, lon in zip(ours, lateral, longitudinal)
    )
    print(
        f"slungwheel on the dense {grid} grid: {int(feasible.sum())}/{len(ours)} feasible; "
        f"largest certificate - grid minimum {below:+.3e} (<= 0 expected)"
    )
    if not math.isfinite(below) or below > ROUNDING:
        raise SystemExit("the numpy physics disagrees with slungwheel's certificates")


if __name__ == "__main__":
    main()
