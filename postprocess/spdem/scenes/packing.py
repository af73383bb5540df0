"""Placing copies of an agglomerate template in the bed cylinder (bed_generation, placement=deposit).

Sequential deposition, one agglomerate at a time (as the paper creates them): for each
new agglomerate ``candidates`` random horizontal positions inside the cylinder are tried;
at each the agglomerate (a sphere of radius ``a`` for this step) is dropped vertically
until it touches the floor or an agglomerate already placed, and the lowest of these
resting places is taken. A randomly rotated copy of the template is put there and
checked sub-sphere by sub-sphere against the walls and the copies already placed (gap
``clearance``); on an overlap another rotation is tried, and after ``rotations`` failed
tries the copy is lifted by 0.1 r_i. LIGGGHTS then settles the bonded copies under
gravity (the deposition only makes a start close to rest, so the settling is short).
"""

from __future__ import annotations

import hashlib
import math
import os
import sys
import time
from pathlib import Path

import numpy as np


def random_rotation(rng: np.random.Generator) -> np.ndarray:
    """Uniform random rotation matrix (from a uniform unit quaternion)."""
    u1, u2, u3 = rng.random(3)
    q = np.array(
        [
            math.sqrt(1 - u1) * math.sin(2 * math.pi * u2),
            math.sqrt(1 - u1) * math.cos(2 * math.pi * u2),
            math.sqrt(u1) * math.sin(2 * math.pi * u3),
            math.sqrt(u1) * math.cos(2 * math.pi * u3),
        ]
    )
    x, y, z, w = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    )


def deposit_centres(n: int, a: float, r_cyl: float, rng: np.random.Generator, candidates: int = 32) -> np.ndarray:
    """Centres of ``n`` spheres of radius ``a`` deposited one at a time at the lowest of
    ``candidates`` vertical drops inside a cylinder of radius ``r_cyl`` on the floor z = 0."""
    if r_cyl <= a:
        raise ValueError("cylinder narrower than the spheres")
    centres = np.zeros((0, 3))
    for _ in range(n):
        rr = (r_cyl - a) * np.sqrt(rng.random(candidates))
        th = 2 * math.pi * rng.random(candidates)
        x, y = rr * np.cos(th), rr * np.sin(th)
        z = np.full(candidates, a)
        if len(centres):
            d2 = (x[:, None] - centres[None, :, 0]) ** 2 + (y[:, None] - centres[None, :, 1]) ** 2
            lift = np.where(d2 < 4 * a * a, centres[None, :, 2] + np.sqrt(np.maximum(4 * a * a - d2, 0.0)), -np.inf)
            z = np.maximum(z, lift.max(axis=1))
        k = int(np.argmin(z))
        centres = np.vstack([centres, [x[k], y[k], z[k]]])
    return centres


def relax_centres(
    centres: np.ndarray, a: float, r_cyl: float, iterations: int = 4000, anneal: int = 3000
) -> np.ndarray:
    """Frictionless spheres of radius ``a`` pushed down by gravity and apart by their
    overlaps (descent of m g z + k/2 overlap^2): gravity is lowered from 0.01 to 2e-4
    (overlap stiffness times a, per step) over ``anneal`` steps, so the packing compacts
    fast and ends with overlaps of a few 0.1 % of a: a dense random packing, as the
    paper's low-friction bed."""
    p = np.array(centres, dtype=float)
    vel = np.zeros_like(p)
    step_max = 0.05 * a
    g0, g1 = 0.01, 2e-4
    for it in range(iterations):
        g = g0 * (g1 / g0) ** min(1.0, it / anneal)
        f = np.zeros_like(p)
        f[:, 2] -= g * a
        d = p[:, None, :] - p[None, :, :]
        dist = np.linalg.norm(d, axis=2)
        np.fill_diagonal(dist, np.inf)
        ov = np.maximum(2 * a - dist, 0.0)
        f += 0.5 * (ov[:, :, None] * d / dist[:, :, None]).sum(axis=1)
        rho = np.hypot(p[:, 0], p[:, 1])
        w = np.maximum(rho + a - r_cyl, 0.0)
        f[:, 0] -= 0.5 * w * p[:, 0] / np.maximum(rho, 1e-30)
        f[:, 1] -= 0.5 * w * p[:, 1] / np.maximum(rho, 1e-30)
        f[:, 2] += 0.5 * np.maximum(a - p[:, 2], 0.0)
        vel = 0.8 * vel + f  # heavy-ball descent: crosses shallow arches
        m = np.linalg.norm(vel, axis=1).max()
        if m > step_max:
            vel *= step_max / m
        p += vel
        if it > anneal and m < 1e-5 * a:
            break
    return p


def place_copies(
    template_xyz: np.ndarray,
    template_r: np.ndarray,
    centres: np.ndarray,
    r_cyl: float,
    rng: np.random.Generator,
    clearance: float,
    rotations: int = 60,
) -> list[np.ndarray]:
    """World positions of one rotated template copy per centre, without overlaps.

    A try is kept when every sub-sphere is inside the cylinder and above the floor and no
    sub-sphere centre of a copy already placed lies within ``2 r_sub + clearance`` of one of its
    own; only the copies whose centre is within two bounding radii of the try's can: their
    points are searched with a k-d tree (the same test as every pair, at a fraction of the cost
    once the bed holds tens of thousands of sub-spheres)."""
    from scipy.spatial import cKDTree

    rsub = float(template_r.max())
    rbound = float(np.linalg.norm(template_xyz, axis=1).max() + rsub)
    placed: list[np.ndarray] = []
    placed_centres = np.zeros((0, 3))
    lim = 2 * rsub + clearance
    t0 = time.time()
    for i, c in enumerate(centres):
        if i and i % max(1, len(centres) // 10) == 0 and time.time() - t0 > 10.0:  # a fine template takes minutes
            print(
                f"[deposit] {i} of {len(centres)} agglomerates placed ({time.time() - t0:.0f} s)",
                file=sys.stderr,
                flush=True,
            )
        c = np.array(c, dtype=float)
        tree, tree_centre = None, None
        for attempt in range(100000):
            rot = random_rotation(rng)
            pts = template_xyz @ rot.T + c
            ok = (np.hypot(pts[:, 0], pts[:, 1]) + rsub <= r_cyl - clearance).all() and (
                pts[:, 2] - rsub >= clearance
            ).all()
            if ok and len(placed):
                if tree is None or not np.array_equal(tree_centre, c):  # the neighbours of this centre
                    close = np.linalg.norm(placed_centres - c, axis=1) < 2 * rbound + lim
                    tree = cKDTree(np.vstack([placed[k] for k in np.flatnonzero(close)])) if close.any() else False
                    tree_centre = c.copy()
                if tree is not False:
                    ok = bool(np.isinf(tree.query(pts, k=1, distance_upper_bound=lim)[0]).all())
            if ok:
                break
            if attempt % rotations == rotations - 1:
                c[2] += 0.1 * rsub
                # pull inwards if the walls are the problem
                rho = math.hypot(c[0], c[1])
                if rho > 0 and rho + rbound > r_cyl:
                    c[:2] *= max(0.0, (rho - 0.05 * rsub) / rho)
        placed.append(pts)
        placed_centres = np.vstack([placed_centres, c])
    return placed


def write_bed_data(
    path: Path,
    copies: list[np.ndarray],
    r_sub: float,
    density: float,
    box: list[float],
    ntypes: int = 2,
    molecules: bool = False,
) -> Path:
    """LIGGGHTS data file (atom_style granular: id type diameter density x y z); the atoms of
    copy k (1-based) have ids (k-1) n + 1 .. k n. With ``molecules``: atom_style hybrid sphere
    molecular (id type x y z diameter density molecule), copy k being molecule k (the rigid
    bodies of bed_generation's settle=rigid)."""
    n = sum(len(c) for c in copies)
    lines = [
        "LIGGGHTS data file: agglomerate copies placed by spdem.scenes.packing",
        "",
        f"{n} atoms",
        f"{ntypes} atom types",
        "",
        f"{box[0]:.9g} {box[1]:.9g} xlo xhi",
        f"{box[2]:.9g} {box[3]:.9g} ylo yhi",
        f"{box[4]:.9g} {box[5]:.9g} zlo zhi",
        "",
        "Atoms",
        "",
    ]
    i = 0
    for k, pts in enumerate(copies, start=1):
        for x, y, z in pts:
            i += 1
            if molecules:
                lines.append(f"{i} 1 {x:.9e} {y:.9e} {z:.9e} {2 * r_sub:.9g} {density:.9g} {k}")
            else:
                lines.append(f"{i} 1 {2 * r_sub:.9g} {density:.9g} {x:.9e} {y:.9e} {z:.9e}")
    Path(path).write_text("\n".join(lines) + "\n")
    return Path(path)


def _cache_dir() -> Path:
    base = os.environ.get("XDG_CACHE_HOME") or os.path.join(os.path.expanduser("~"), ".cache")
    return Path(base) / "spdem-scenes" / "deposit"


def deposit_bed(
    template_xyz: np.ndarray,
    template_r: np.ndarray,
    n_agg: int,
    r_cyl: float,
    a: float,
    seed: int,
    candidates: int = 32,
    clearance_factor: float = 0.02,
) -> list[np.ndarray]:
    """Copies of the template deposited in the cylinder (deterministic for a seed; the
    result is cached on disk by its inputs, since the relaxation takes seconds)."""
    key = hashlib.sha256(
        np.ascontiguousarray(template_xyz).tobytes()
        + np.ascontiguousarray(template_r).tobytes()
        + repr((n_agg, r_cyl, a, seed, candidates, clearance_factor, 2)).encode()
    ).hexdigest()[:24]
    cache = _cache_dir() / f"{key}.npy"
    if cache.is_file():
        try:
            arr = np.load(cache)
            return [arr[i] for i in range(len(arr))]
        except (OSError, ValueError):
            pass
    copies = _deposit_bed(template_xyz, template_r, n_agg, r_cyl, a, seed, candidates, clearance_factor)
    try:
        cache.parent.mkdir(parents=True, exist_ok=True)
        tmp = cache.with_name(cache.stem + ".tmp.npy")
        np.save(tmp, np.stack(copies))
        tmp.replace(cache)
    except OSError:
        pass
    return copies


def _deposit_bed(
    template_xyz: np.ndarray,
    template_r: np.ndarray,
    n_agg: int,
    r_cyl: float,
    a: float,
    seed: int,
    candidates: int,
    clearance_factor: float,
) -> list[np.ndarray]:
    rng = np.random.default_rng(seed)
    centres = deposit_centres(n_agg, a, r_cyl, rng, candidates)
    centres = relax_centres(centres, a, r_cyl)
    return place_copies(
        template_xyz - template_xyz.mean(0), template_r, centres, r_cyl, rng, clearance_factor * float(template_r.max())
    )
