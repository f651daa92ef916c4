"""Overhead of the Python package over the Rust library, and microkin against SciPy.

    python benches/python/overhead.py            # from the repository root, microkin installed

1. One warm torsion `Robot.shape()` call (fixtures/ctr-three-tube.ron, its actuation, the
   full equilibrium search and a 101-point backbone) against the same `solve_shape` call
   timed in a Rust loop (`microkin._bench`, same build, GIL released).
2. A batch: `Robot.shapes()` over 10 000 rows of a rotation trajectory (and reading the
   tips out as an (N, 3) array) against `BatchSolver::solve` over the same rows in Rust,
   per shape.
3. The same torsion model written as a Python user would with SciPy: shooting from the
   base (Dupont et al. 2010; docs/models.md §3) with `solve_ivp` (DOP853, rtol 1e-10) for the
   tube angles, twist rates and the backbone frame, and `scipy.optimize.root` on the n
   unknown base twist rates u_iz(0) from zero twist. Reports microkin's speed-up and the
   distance between the two tips.

Timings are medians of repeated runs (`timeit`); the machine is shared, so read ratios
from one run of the script rather than across runs.
"""

import pathlib
import platform
import statistics
import timeit

import numpy as np

import microkin
from microkin import _microkin

ROOT = pathlib.Path(__file__).resolve().parents[2]
THREE = str(ROOT / "fixtures" / "ctr-three-tube.ron")


def median_seconds(call, number, repeat):
    return statistics.median(t / number for t in timeit.repeat(call, number=number, repeat=repeat))


def machine():
    model = "unknown CPU"
    try:
        for line in open("/proc/cpuinfo"):
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    import os
    return f"{model}, {os.cpu_count()} vCPUs, {platform.system()}, Python {platform.python_version()}"


# ----------------------------------------------------------------------------- SciPy model
def scipy_tip(tubes, rotations, translations):
    """The torsionally compliant model by shooting, as a SciPy user would write it."""
    from scipy.integrate import solve_ivp
    from scipy.optimize import root

    n = len(tubes)
    od = np.array([t["outer_diameter"] for t in tubes])
    idia = np.array([t["inner_diameter"] for t in tubes])
    E = np.array([t["youngs_modulus"] for t in tubes])
    nu = np.array([t["poisson_ratio"] for t in tubes])
    straight = np.array([t["straight_length"] for t in tubes])
    curved = np.array([t["curved_length"] for t in tubes])
    kappa = np.array([t["curvature"] for t in tubes])
    alpha = np.asarray(rotations, float)
    beta = np.asarray(translations, float)
    k = E * np.pi * (od**4 - idia**4) / 64.0          # bending stiffness E·I
    GJ = k / (1.0 + nu)                               # G·J = E·I/(1+ν) since J = 2I
    tip = beta + straight + curved                    # ℓ_i, each tube's tip
    bend_start = beta + straight                      # where its curved part starts
    breaks = sorted({0.0, *[b for b in bend_start if b > 0], *tip})
    breaks = [b for b in breaks if b >= 0.0]

    def rhs(s, y, present, curved_now):
        psi, uz, R = y[:n], y[n:2 * n], y[2 * n + 3:].reshape(3, 3)
        K = k[present].sum()
        kk = np.where(curved_now, k * kappa, 0.0) * present
        b = np.array([kk @ np.cos(psi), kk @ np.sin(psi)]) / K
        u = np.array([-b[1], b[0], 0.0])
        duz = np.zeros(n)
        for i in np.flatnonzero(present):
            duz[i] = kk[i] / (GJ[i] * K) * np.sum(kk * np.sin(psi[i] - psi))
        ux = np.array([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]])
        dpsi = np.where(present, uz, 0.0)
        return np.concatenate([dpsi, np.where(present, duz, 0.0), R[:, 2], (R @ ux).ravel()])

    def integrate(uz0):
        y = np.concatenate([alpha - beta * uz0, uz0, np.zeros(3), np.eye(3).ravel()])
        tip_uz = np.zeros(n)
        for a, b in zip(breaks[:-1], breaks[1:]):
            mid = 0.5 * (a + b)
            present = tip > mid
            curved_now = bend_start < mid
            sol = solve_ivp(rhs, (a, b), y, method="DOP853", rtol=1e-10, atol=1e-12,
                            args=(present, curved_now))
            y = sol.y[:, -1]
            for i in range(n):
                if abs(tip[i] - b) < 1e-15:
                    tip_uz[i] = y[n + i]
        return y, tip_uz

    solution = root(lambda uz0: integrate(uz0)[1], np.zeros(n), method="hybr", options={"xtol": 1e-12})
    y, _ = integrate(solution.x)
    return y[2 * n:2 * n + 3], solution


def main():
    robot = microkin.Robot.from_ron(THREE)
    rotations, translations = robot.rotations, robot.translations
    rows = []

    # Rust and Python are timed in alternating rounds, so that load from other processes
    # on the shared machine falls on both alike; each figure is the median of the rounds.
    def interleaved(rust_round, python_round, rounds):
        rust, python = [], []
        for _ in range(rounds):
            rust.append(rust_round())
            python.append(python_round())
        return statistics.median(rust), statistics.median(python)

    # 1. one warm shape() against solve_shape in Rust
    robot.shape(rotations, translations)  # warm-up (caches, page faults)
    rust, python = interleaved(
        lambda: statistics.median(_microkin._bench.solve_shape_seconds(robot, rotations, translations, 20)),
        lambda: median_seconds(lambda: robot.shape(rotations, translations), 20, 1),
        9)
    rows.append(("one torsion `shape()` (full search, 101-point backbone)", rust, python))
    rust_b, with_backbone = interleaved(
        lambda: statistics.median(_microkin._bench.solve_shape_seconds(robot, rotations, translations, 20)),
        lambda: median_seconds(lambda: robot.shape(rotations, translations).backbone, 20, 1),
        9)
    rows.append(("the same, reading `.backbone` (101×3 array)", rust_b, with_backbone))

    # 2. a batch of 10 000 rows along a rotation trajectory
    n = 10_000
    t = np.linspace(0.0, 1.0, n)
    batch_rotations = np.column_stack([np.zeros(n), 2.0 * t, 4.0 * t])
    batch_translations = np.tile(translations, (n, 1))
    robot.shapes(batch_rotations, batch_translations)
    rust_batch, python_batch = interleaved(
        lambda: _microkin._bench.batch_seconds(robot, batch_rotations, batch_translations, 1)[0],
        lambda: median_seconds(lambda: robot.shapes(batch_rotations, batch_translations).tip, 1, 1),
        7)
    rows.append((f"`shapes()` of {n} rows, `.tip` read, per shape", rust_batch / n, python_batch / n))

    print(f"machine: {machine()}\n")
    print("| call | Rust (library) | Python (microkin) | ratio |")
    print("|---|---|---|---|")
    for name, r, p in rows:
        print(f"| {name} | {r * 1e6:.1f} µs | {p * 1e6:.1f} µs | {p / r:.3f}× |")

    # 3. SciPy
    try:
        import scipy  # noqa: F401
    except ImportError:
        print("\n(SciPy not installed: the side-by-side comparison is skipped)")
        return
    tubes = robot.tube_dicts
    tip, solution = scipy_tip(tubes, rotations, translations)
    scipy_seconds = median_seconds(lambda: scipy_tip(tubes, rotations, translations), 1, 3)
    shape = robot.shape(rotations, translations)
    gap = np.linalg.norm(tip - shape.tip)
    print(f"\nSciPy shooting (solve_ivp DOP853 rtol 1e-10 + root hybr, one start from zero twist): "
          f"{scipy_seconds * 1e3:.1f} ms per solve, converged={solution.success}")
    print(f"microkin shape() (multi-start search of every equilibrium + backbone): {python * 1e3:.2f} ms "
          f"→ {scipy_seconds / python:.0f}× faster")
    warm = python_batch / n
    print(f"microkin per shape in a batch along a trajectory (shapes(), 2 threads): {warm * 1e6:.1f} µs "
          f"→ {scipy_seconds / warm:.0f}× faster")
    print(f"tips agree to {gap:.2e} m (SciPy {tip}, microkin {shape.tip})")


if __name__ == "__main__":
    main()
