"""Field values: potentials at 10,000 points per frequency against one frequency's solve, and
against Capytaine's free-surface elevation on the same mesh.

A sphere of radius 1 m cut at z = 0 (the benchmark's hemisphere, ``--panels`` panels), one
heading, no symmetry, deep water or depth ``--depth``; the points are a square grid on z = 0 from
-6 to 6 m outside the hull. A sweep of four frequencies (K a = 0.5 ... 2); for each tool the time
of one frequency's solve within the sweep (wavebody: the frequencies after the first, whose time
holds the sweep's frequency-independent part; Capytaine: each frequency solved afresh) and of the
field evaluation that follows it (wavebody: every radiation and diffraction potential at the
points, with the points inside a body found; Capytaine: ``compute_free_surface_elevation`` of the
diffraction result), the best of each; the two tools alternated ``--alternate`` times, each one's
best kept (the machine's speed drifts).

Usage::

    python benchmarks/bench_field.py                         # 1936 panels, 10,000 points
    python benchmarks/bench_field.py --points 2500 --alternate 1

Capytaine is optional (``pip install -e '.[bench]'``).
"""

from __future__ import annotations

import argparse
import time

import numpy as np

G = 9.81


def _points(n: int) -> np.ndarray:
    side = int(np.ceil(np.sqrt(n / (1 - np.pi / 144))))
    x = np.linspace(-6.0, 6.0, side)
    gx, gy = np.meshgrid(x, x)
    pts = np.stack([gx.ravel(), gy.ravel(), np.zeros(gx.size)], axis=1)
    return pts[np.hypot(pts[:, 0], pts[:, 1]) > 1.05][:n]


OMEGA = np.sqrt(G * np.array([0.5, 1.0, 1.5, 2.0]))


def _wavebody(panels: int, points: np.ndarray, depth: float) -> tuple[float, float]:
    from wavebody.mesh.shapes import sphere
    from wavebody.post.field import field_potentials
    from wavebody.sweep.driver import frequency_results

    hull = sphere(radius=1.0, center=(0.0, 0.0, 0.0), panels=panels)
    [(_, _, warm)] = frequency_results(hull, omega=OMEGA[:1], water_depth=depth, symmetry="none")
    field_potentials(warm, points[:1000])  # compiled kernels from their cache
    solves, fields = [], []
    t0 = time.perf_counter()
    for i, _, result in frequency_results(hull, omega=OMEGA, water_depth=depth, symmetry="none"):
        t1 = time.perf_counter()
        field_potentials(result, points)
        if i > 0:
            solves.append(t1 - t0)
        fields.append(time.perf_counter() - t1)
        t0 = time.perf_counter()
    return min(solves), min(fields)


def _capytaine(panels: int, points: np.ndarray, depth: float) -> tuple[float, float]:
    import capytaine as cpt

    from wavebody.mesh.shapes import sphere

    hull = sphere(radius=1.0, center=(0.0, 0.0, 0.0), panels=panels)
    mesh = cpt.Mesh(vertices=np.asarray(hull.vertices), faces=np.asarray(hull.faces))
    body = cpt.FloatingBody(mesh=mesh, dofs=cpt.rigid_body_dofs(rotation_center=(0, 0, 0)))
    solver = cpt.BEMSolver()
    h = depth if np.isfinite(depth) else np.inf
    warm = solver.solve(cpt.DiffractionProblem(body=body, omega=1.0, wave_direction=0.0, water_depth=h),
                        keep_details=True)
    solver.compute_free_surface_elevation(points[:10, :2], warm)
    solves, fields = [], []
    for w in OMEGA:
        problems = [cpt.DiffractionProblem(body=body, omega=w, wave_direction=0.0, water_depth=h)]
        problems += [cpt.RadiationProblem(body=body, omega=w, radiating_dof=d, water_depth=h) for d in body.dofs]
        t0 = time.perf_counter()
        results = [solver.solve(p, keep_details=True) for p in problems]
        t1 = time.perf_counter()
        solver.compute_free_surface_elevation(points[:, :2], results[0])
        solves.append(t1 - t0)
        fields.append(time.perf_counter() - t1)
    return min(solves), min(fields)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--panels", type=int, default=1936)
    parser.add_argument("--points", type=int, default=10000)
    parser.add_argument("--depth", type=float, default=np.inf)
    parser.add_argument("--alternate", type=int, default=2)
    args = parser.parse_args()
    points = _points(args.points)
    best = {"wavebody": [np.inf, np.inf], "capytaine": [np.inf, np.inf]}
    for _ in range(args.alternate):
        for name, run in (("wavebody", _wavebody), ("capytaine", _capytaine)):
            try:
                solve, field = run(args.panels, points, args.depth)
            except ImportError:
                continue
            best[name] = [min(best[name][0], solve), min(best[name][1], field)]
    print("| tool | panels | points | depth | solve s/freq | field s/freq | field / solve |")
    print("|---|---|---|---|---|---|---|")
    for name, (solve, field) in best.items():
        if np.isfinite(solve):
            print(f"| {name} | {args.panels} | {points.shape[0]} | {args.depth:g} | {solve:.3f} | {field:.3f} | "
                  f"{field / solve:.2f} |")
    if all(np.isfinite(v[1]) for v in best.values()):
        print(f"\nfield evaluation, wavebody / Capytaine: {best['wavebody'][1] / best['capytaine'][1]:.2f}")


if __name__ == "__main__":
    main()
