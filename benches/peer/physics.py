"""The slung load's quartics and Hurwitz margins in numpy, for the peer
comparison (docs/physics.md; mirrors crates/model/src/system.rs and
quartic.rs, and stability::quartic_eta).

Every function broadcasts: designs along the leading axes, the envelope
grid along the trailing ones, so that a whole population is evaluated over
a whole grid in one call.
"""

import tomllib
from dataclasses import dataclass

import numpy as np

GRAVITY = {"imperial": 32.174, "si": 9.80665}
# C1 = kp m1 r^2 and A1 = kt m1 r^2 (polar, transverse).
WHEEL_FACTORS = {"disk": (0.5, 0.25), "ring": (1.0, 0.5)}
# What eta is taken to be when some coefficient is not positive (the
# solver's -inf): far below any requirement, but finite, so that
# constraint violations stay comparable.
UNSTABLE_ETA = -1.0e3


@dataclass(frozen=True)
class Problem:
    """The parts of a problem file the comparison needs."""

    name: str
    weight: float
    mass: float
    gyration_squared: tuple  # (kx^2, ky^2, kz^2) of the box without wheel
    aero: dict
    drag_to_weight: tuple  # (lo, hi)
    cable_length: tuple  # (lo, hi)
    polar_factor: float
    transverse_factor: float
    radius: tuple  # (lo, hi)
    weight_fraction: tuple  # (lo, hi)
    max_tip_speed: float
    lateral_min: float
    longitudinal_min: float


def hurwitz_requirement(margin, mode):
    if set(margin) != {"hurwitz"}:
        raise SystemExit(f"stability.{mode}: the peer supports only hurwitz margins, not {margin}")
    return float(margin["hurwitz"])


def read_problem(path):
    """Reads a problem file (docs/formats.md); trusts it, as slungwheel validates."""
    with open(path, "rb") as f:
        doc = tomllib.load(f)
    load = doc["load"]
    if "gyration" in load:
        kx, ky, kz = load["gyration"]
        gyration_squared = (kx * kx, ky * ky, kz * kz)
    else:
        lx2, ly2, lz2 = load["length"] ** 2, load["width"] ** 2, load["height"] ** 2
        gyration_squared = ((ly2 + lz2) / 12, (lx2 + lz2) / 12, (lx2 + ly2) / 12)
    wheel = doc["wheel"]
    polar, transverse = WHEEL_FACTORS[wheel["shape"]]
    weight = float(load["weight"])
    return Problem(
        name=doc["name"],
        weight=weight,
        mass=weight / GRAVITY[doc["units"]],
        gyration_squared=gyration_squared,
        aero={k: float(v) for k, v in doc["aero"].items()},
        drag_to_weight=tuple(map(float, doc["envelope"]["drag_to_weight"])),
        cable_length=tuple(map(float, doc["envelope"]["cable_length"])),
        polar_factor=polar,
        transverse_factor=transverse,
        radius=tuple(map(float, wheel["radius"])),
        weight_fraction=tuple(map(float, wheel["weight_fraction"])),
        max_tip_speed=float(wheel["max_tip_speed"]),
        lateral_min=hurwitz_requirement(doc["stability"]["lateral"], "lateral"),
        longitudinal_min=hurwitz_requirement(doc["stability"]["longitudinal"], "longitudinal"),
    )


def mass_properties(p, fraction, radius, spin):
    """(m, C1, A', B', C', H) of box plus wheel, each shaped like the inputs."""
    m1 = fraction * p.mass
    mb = p.mass - m1
    kx2, ky2, kz2 = p.gyration_squared
    r2 = radius * radius
    c1 = p.polar_factor * m1 * r2
    a1 = p.transverse_factor * m1 * r2
    return {
        "m": p.mass,
        "c1": c1,
        "a_roll": mb * kx2 + a1,
        "b_pitch": mb * ky2 + c1,
        "c_yaw": mb * kz2 + a1,
        "h": c1 * spin,
    }


def flight(p, drag_to_weight):
    """Steady flight and stability derivatives at D/W = drag_to_weight."""
    a = p.aero
    drag = drag_to_weight * p.weight
    q = drag / (a["reference_area"] * a["cd"])
    u0 = np.sqrt(2 * q / a["air_density"])
    qs = q * a["reference_area"]
    secant = np.hypot(drag_to_weight, 1.0)
    return {
        "u0": u0,
        "sin_gamma": drag_to_weight / secant,
        "cos_gamma": 1 / secant,
        "x0": -drag,
        "xu": -2 * drag / u0,
        "zw": -qs * (a["cl_alpha"] + a["cd"]) / u0,
        "mw": qs * a["reference_length"] * a["cm_alpha"] / u0,
        "yv": qs * a["cy_beta"] / u0,
        "nv": qs * a["reference_length"] * a["cn_beta"] / u0,
    }


def longitudinal_quartic(mp, f, l):
    """Seed Eq. (3) with B' = Bb + C1: [a0, ..., a4]."""
    b = mp["b_pitch"]
    a = l * f["sin_gamma"]
    h = l * f["cos_gamma"]
    a2, h2, l2 = a * a, h * h, l * l
    return (
        mp["m"] * b * l2,
        -(a2 * b * f["zw"] + h2 * b * f["xu"]),
        -(l2 * mp["m"] * f["u0"] * f["mw"] + l2 / a * b * f["x0"]),
        h2 * f["u0"] * f["xu"] * f["mw"] + a2 * f["mw"] * f["x0"],
        l2 / a * f["x0"] * f["u0"] * f["mw"],
    )


def lateral_quartic(mp, f, l):
    """Seed Eq. (4) with H = C1 w1, written with s = H^2/A': [a0, ..., a4]."""
    m, c = mp["m"], mp["c_yaw"]
    s = mp["h"] ** 2 / mp["a_roll"]
    a = l * f["sin_gamma"]
    return (
        m * c,
        -f["yv"] * c,
        -f["x0"] * c / a + f["nv"] * m * f["u0"] + s * m,
        -f["nv"] * f["x0"] - s * f["yv"],
        -f["nv"] * f["u0"] * f["x0"] / a - s * f["x0"] / a,
    )


def eta(a):
    """eta = 1 - a0 a3/(a1 a2) - a1 a4/(a2 a3), UNSTABLE_ETA unless every ai > 0."""
    a0, a1, a2, a3, a4 = np.broadcast_arrays(*a)
    positive = (a0 > 0) & (a1 > 0) & (a2 > 0) & (a3 > 0) & (a4 > 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        value = 1 - a0 * a3 / (a1 * a2) - a1 * a4 / (a2 * a3)
    return np.where(positive, value, UNSTABLE_ETA)


def worst_margins(p, fraction, radius, spin, n_delta, n_cable):
    """Each design's smallest lateral and longitudinal eta over an
    n_delta x n_cable grid of the envelope (linear in both)."""
    fraction, radius, spin = (np.asarray(x, dtype=float)[..., None, None] for x in (fraction, radius, spin))
    delta = np.linspace(*p.drag_to_weight, n_delta)[:, None]
    cable = np.linspace(*p.cable_length, n_cable)[None, :]
    mp = mass_properties(p, fraction, radius, spin)
    f = flight(p, delta)
    lateral = eta(lateral_quartic(mp, f, cable)).min(axis=(-2, -1))
    longitudinal = eta(longitudinal_quartic(mp, f, cable)).min(axis=(-2, -1))
    return lateral, longitudinal


def spin_energy(p, fraction, radius, spin):
    """E = 1/2 C1 w1^2."""
    return 0.5 * p.polar_factor * fraction * p.mass * radius**2 * spin**2
