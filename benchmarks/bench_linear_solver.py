"""The LU against GMRES per frequency on mid-size hulls: where ``linear_solver="auto"`` switches.

Each hull is solved for 6 frequencies (K a = 0.3 ... 2, deep water, one heading) with
``linear_solver="lu"`` and ``"gmres"``, the two alternated ``--repeat`` times and the best of each
kept; without symmetry, and the barge once with its two mirror planes (four small systems, which
the stacked LU solves together).

Usage::

    python benchmarks/bench_linear_solver.py
"""

from __future__ import annotations

import argparse
import time

import numpy as np

G = 9.81


def main() -> None:
    from wavebody.mesh.shapes import box, sphere
    from wavebody.sweep.driver import solve

    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    omega = np.sqrt(G * np.linspace(0.3, 2.0, 6))
    barge = box(size=(4.0, 1.5, 1.0), center=(0.0, 0.0, -0.25), panels=1000)
    cases = [("hemisphere", sphere(1.0, panels=600), "none"), ("hemisphere", sphere(1.0, panels=1000), "none"),
             ("barge (rotated)", barge.rotated_z(0.3), "none"), ("hemisphere", sphere(1.0, panels=1400), "none"),
             ("barge, two mirror planes", barge, ("xz", "yz"))]
    print("| hull | panels | LU s/freq | GMRES s/freq |")
    print("|---|---|---|---|")
    for name, mesh, symmetry in cases:
        best = {"lu": np.inf, "gmres": np.inf}
        solve(mesh, omega=omega[:1], symmetry=symmetry)  # compiled kernels from their cache
        for _ in range(args.repeat):
            for method in best:
                t0 = time.perf_counter()
                solve(mesh, omega=omega, symmetry=symmetry, linear_solver=method)
                best[method] = min(best[method], (time.perf_counter() - t0) / omega.size)
        print(f"| {name} | {mesh.nb_faces} | {best['lu']:.3f} | {best['gmres']:.3f} |")


if __name__ == "__main__":
    main()
