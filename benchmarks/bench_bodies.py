"""Two bodies solved together against one body of as many panels, and against Capytaine.

Rows: two vertical cylinders (radius 1 m, draft 1 m, 6 m apart, N panels each, 12 DOFs) solved as
one problem by wavebody; one cylinder of about 2N panels (6 DOFs) by wavebody; the same two
cylinders by Capytaine (a multibody of two ``FloatingBody``, 12 radiating DOFs). One heading, deep
water, no symmetry, 8 frequencies over k a = 0.2 ... 2. Each worker is a fresh process (its peak
RSS is its own) and times ``--repeat`` sweeps after one that fills the kernels' cache; the three
are alternated ``--alternate`` times and each one's best is kept, since the machine's speed drifts.

``vertical_cylinder(panels=...)`` gives about as many panels as asked (``--sizes`` 500, 1000 give
500 and 980 per body): the one cylinder is the mesh whose count is nearest twice the body's, and
the table gives both counts. Below ``wavebody.bem.linear.ITERATIVE_MIN_UNKNOWNS`` unknowns (1500)
"auto" solves by LU (O(N^3)), from there by GMRES (O(N^2) per iteration): the 1000-unknown rows
(N = 500) solve by LU, the 2000-unknown ones by GMRES.

With ``--cpu`` the workers run on one thread (numba and BLAS) and report processor seconds: the
work, which a loaded machine disturbs far less than the wall time of two threads.

Usage::

    python benchmarks/bench_bodies.py                    # N = 500 and 1000
    python benchmarks/bench_bodies.py --sizes 300 --alternate 1 --repeat 1    # quick
    python benchmarks/bench_bodies.py --cpu          # one thread, processor time

Capytaine is optional (``pip install -e '.[bench]'``); without it its column reads "n/a".
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

G, RHO = 9.81, 1000.0
SPACING = 6.0
KA = np.linspace(0.2, 2.0, 8)
# wavebody as shipped (with its validity diagnostics), wavebody bare (the loads only, as Capytaine
# computes them), Capytaine
KINDS = ("two", "one", "two-bare", "one-bare", "capytaine")
# the workers' clock: wall time, or with --cpu (one thread) processor time
CLOCK = time.process_time if os.environ.get("BENCH_BODIES_CPU") == "1" else time.perf_counter
ONE_THREAD = {"NUMBA_NUM_THREADS": "1", "OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1", "MKL_NUM_THREADS": "1",
              "BENCH_BODIES_CPU": "1"}


def _cylinder(panels: int):
    from wavebody.mesh.shapes import vertical_cylinder

    return vertical_cylinder(1.0, draft=1.0, panels=panels)


def _twice(panels: int):
    """The cylinder whose panel count is nearest twice that of ``_cylinder(panels)`` (the mesher's
    counts come in steps of a few per cent)."""
    target = 2 * _cylinder(panels).nb_faces
    meshes = [_cylinder(p) for p in range(int(0.9 * target), int(1.1 * target) + 1, 4)]
    return min(meshes, key=lambda m: (abs(m.nb_faces - target), m.nb_faces))


def _meshes(which: str, panels: int):
    if which == "one":
        return [_twice(panels)]
    hull = _cylinder(panels)
    return [hull, hull.translated((SPACING, 0.0, 0.0))]


def _wavebody(which: str, panels: int, repeat: int) -> list[float]:
    import wavebody as wb
    from wavebody.options import SolverOptions

    which, _, bare = which.partition("-")
    meshes = _meshes(which, panels)
    bodies = [wb.FloatingBody(m, name=f"b{i}", rotation_center=(SPACING * i, 0.0, 0.0)) for i, m in enumerate(meshes)]
    target = bodies if len(bodies) > 1 else bodies[0]
    omega = np.sqrt(G * KA)
    options = SolverOptions(symmetry="none", diagnostics=not bare)
    wb.solve(target, omega=omega[:1], rho=RHO, g=G, options=options)  # the compiled kernels from their cache
    times = []
    for _ in range(repeat):
        t0 = CLOCK()
        wb.solve(target, omega=omega, rho=RHO, g=G, options=options)
        times.append((CLOCK() - t0) / len(omega))
    return times


def _capytaine(panels: int, repeat: int) -> list[float]:
    import capytaine as cpt

    bodies = []
    for i, m in enumerate(_meshes("two", panels)):
        mesh = cpt.Mesh(vertices=np.array(m.vertices), faces=np.array(m.faces))
        bodies.append(cpt.FloatingBody(mesh=mesh, dofs=cpt.rigid_body_dofs(rotation_center=(SPACING * i, 0, 0)),
                                       name=f"b{i}"))
    both = bodies[0] + bodies[1]
    solver = cpt.BEMSolver()
    omega = np.sqrt(G * KA)

    def problems():
        out = []
        for w in omega:
            out += [cpt.RadiationProblem(body=both, radiating_dof=d, omega=w, rho=RHO, g=G) for d in both.dofs]
            out.append(cpt.DiffractionProblem(body=both, wave_direction=0.0, omega=w, rho=RHO, g=G))
        return out

    times = []
    for _ in range(repeat):
        t0 = CLOCK()
        solver.solve_all(problems(), progress_bar=False, _check_wavelength=False)
        times.append((CLOCK() - t0) / len(omega))
    return times


def worker(kind: str, panels: int, repeat: int) -> None:
    try:
        times = _capytaine(panels, repeat) if kind == "capytaine" else _wavebody(kind, panels, repeat)
    except ImportError as exc:
        print("JSON" + json.dumps({"error": str(exc)[:60]}))
        return
    panels = sum(m.nb_faces for m in _meshes(kind.partition("-")[0] if kind != "capytaine" else "two", panels))
    print("JSON" + json.dumps({"best": min(times), "peak_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
                               / 1024.0, "panels": panels}))


def run(kind: str, panels: int, repeat: int, cpu: bool = False) -> dict:
    cmd = [sys.executable, str(Path(__file__).resolve()), "--worker", kind, "--panels", str(panels), "--repeat",
           str(repeat)]
    env = dict(os.environ, **ONE_THREAD) if cpu else None
    proc = subprocess.run(cmd, capture_output=True, text=True, env=env)
    for line in proc.stdout.splitlines():
        if line.startswith("JSON"):
            return json.loads(line[4:])
    return {"error": (proc.stderr.strip().splitlines() or ["failed"])[-1][:60]}


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="500,1000", help="panels per body, comma-separated")
    parser.add_argument("--repeat", type=int, default=2)
    parser.add_argument("--alternate", type=int, default=2)
    parser.add_argument("--worker", choices=KINDS)
    parser.add_argument("--panels", type=int, default=500)
    parser.add_argument("--cpu", action="store_true", help="one thread, processor seconds (the work)")
    args = parser.parse_args(argv)
    if args.worker:
        worker(args.worker, args.panels, args.repeat)
        return 0
    clock = "processor seconds on one thread" if args.cpu else "seconds"
    print(f"{clock} per frequency (best of the alternated runs); 'bare': without the validity diagnostics")
    print(f"{'N per body':>10} {'panels':>10} {'two':>7} {'one 2N':>7} {'two/one':>8} {'two bare':>9} {'one bare':>9} "
          f"{'two/one':>8} {'Capytaine':>10} {'two/cpt':>8} {'bare/cpt':>9} {'MB two':>7} {'MB cpt':>7}")
    for n in (int(s) for s in args.sizes.split(",")):
        best: dict[str, dict] = {}
        for _ in range(args.alternate):
            for kind in KINDS:
                r = run(kind, n, args.repeat, args.cpu)
                if "best" in r and ("best" not in best.get(kind, {}) or r["best"] < best[kind]["best"]):
                    best[kind] = r
                best.setdefault(kind, r)
        two, one, two_b, one_b, cpt = (best[k].get("best", np.nan) for k in KINDS)
        mb_two, mb_cpt = (best[k].get("peak_mb", np.nan) for k in ("two", "capytaine"))
        counts = "/".join(str(best[k].get("panels", "?")) for k in ("two", "one"))
        print(f"{n:>10} {counts:>10} {two:>7.3f} {one:>7.3f} {two / one:>8.2f} {two_b:>9.3f} {one_b:>9.3f} "
              f"{two_b / one_b:>8.2f} {cpt:>10.3f} {two / cpt:>8.2f} {two_b / cpt:>9.2f} {mb_two:>7.0f} {mb_cpt:>7.0f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
