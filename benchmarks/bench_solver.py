"""Wall time per frequency and peak memory of wavebody against Capytaine on the same mesh.

Each measurement runs in a fresh subprocess (so peak RSS is the solver's own), solves a sweep of
frequencies for 6 radiating DOFs and 1 heading, and reports the median of the repeats. The
accuracy column compares a33 with Hulme (1982) at the same frequencies for the hemisphere.
"MB" is the peak RSS of the process, "MB+" that peak less the peak after the imports and a solve
of a tiny body (the interpreter, the libraries and their compiled code): the solver's own memory,
to compare with "2cN2 MB", two complex N x N matrices. A last table gives wavebody's finite-depth
time over its deep-water time on the same mesh.

Usage::

    python benchmarks/bench_solver.py            # full table
    python benchmarks/bench_solver.py --quick    # small CI-sized run
    python benchmarks/bench_solver.py --bare     # also wavebody without its validity diagnostics

Capytaine is optional (``pip install -e '.[bench]'``); without it its columns read "n/a".

With ``--symmetries none,planes,rotation`` each case also gets a row with its rotational
symmetry about the z axis (the hemisphere's azimuthal count; the cylinder meshed with polar end
disks for it), solved by wavebody with ``symmetry="rotation:n"`` and by Capytaine with a
``RotationSymmetricMesh`` of the same sector; the symmetry column reads ``rot<n>``.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
G, RHO = 9.81, 1000.0


def _hulme_a33(kas):
    path = HERE.parent / "tests" / "validation" / "reference" / "hulme1982_hemisphere_heave.csv"
    rows = [line.split(",") for line in path.read_text().splitlines() if line and not line.startswith("#")][1:]
    ka = np.array([float(r[0]) for r in rows])
    a33 = np.array([float(r[1]) for r in rows])
    keep = np.isfinite(ka)
    return np.interp(kas, ka[keep], a33[keep])


def _mesh(case: str, panels: int, symmetry: str = "none"):
    """The mesh of ``case``; for the rotation rows the cylinder's end disk is polar (the default
    square core is only 4-fold symmetric)."""
    from wavebody.mesh.shapes import box, sphere, vertical_cylinder

    if case == "hemisphere":
        return sphere(radius=1.0, center=(0.0, 0.0, 0.0), panels=panels)
    if case == "cylinder":
        disk = "polar" if symmetry == "rotation" else "square"
        return vertical_cylinder(1.0, draft=0.5, panels=panels, clustering=True, disk=disk)
    if case == "barge":
        return box(size=(4.0, 1.5, 1.0), center=(0.0, 0.0, -0.25), panels=panels).rotated_z(0.3).translated((0.2, 0.1, 0))
    raise ValueError(case)


def _baseline_mb(solver: str, depth: str) -> float:
    """Peak RSS (MB) after the solver's imports and one solve of a tiny body (its compiled code
    and caches loaded): what the table's "MB+" columns subtract."""
    import resource

    tiny = _mesh("hemisphere", 60)
    omega = [np.sqrt(0.5 * G)]
    h = np.inf if depth == "inf" else float(depth)
    if solver == "wavebody":
        from wavebody.bem.solver import solve

        solve(tiny, omega=omega, rho=RHO, g=G, water_depth=h, symmetry="none")
    elif solver == "capytaine":
        import capytaine as cpt

        body = cpt.FloatingBody(mesh=cpt.Mesh(vertices=np.array(tiny.vertices), faces=np.array(tiny.faces)),
                                dofs=cpt.rigid_body_dofs(rotation_center=(0, 0, 0)))
        cpt.BEMSolver().solve(cpt.RadiationProblem(body=body, radiating_dof="Heave", omega=omega[0], rho=RHO, g=G,
                                                   water_depth=h), _check_wavelength=False)
    else:
        import scipy.linalg  # noqa: F401
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def worker(args) -> dict:
    """Run one solver on one case; print a JSON line with timings and results."""
    import resource

    base_mb = _baseline_mb(args.solver, args.depth)
    mesh = _mesh(args.case, args.panels, args.symmetry)
    # frequencies at Hulme's tabulated ka (0.2, 0.4, ..., 2.0), so that the accuracy column needs no
    # interpolation of the reference
    table = np.round(np.arange(0.2, 2.01, 0.2), 6)
    kas = table[np.unique(np.round(np.linspace(0, len(table) - 1, args.nfreq)).astype(int))]
    omega = np.sqrt(kas * G)
    depth = np.inf if args.depth == "inf" else float(args.depth)
    from wavebody.bem.symmetry import detect_planes, detect_rotation, half_mesh, rotation_symmetrized, sector_mesh

    planes = detect_planes(mesh) if args.symmetry == "planes" else ()
    order = detect_rotation(mesh) if args.symmetry == "rotation" else 0
    out = {"panels": mesh.nb_faces, "planes": f"rot{order}" if order else "+".join(planes) or "none"}
    if (args.symmetry == "planes" and not planes) or (args.symmetry == "rotation" and not order):
        print("JSON" + json.dumps({**out, "error": "no symmetry"}))
        return out
    if order:
        mesh = rotation_symmetrized(mesh, order)  # both codes on the same sector, in the same order
    if args.solver == "wavebody":
        from wavebody.bem.solver import solve

        sym = f"rotation:{order}" if order else "auto" if planes else "none"
        diag = not args.bare  # bare: the loads only (Capytaine's outputs), no validity diagnostics
        solve(mesh, omega=omega[:1], rho=RHO, g=G, water_depth=depth, symmetry=sym, diagnostics=diag)  # numba's cache
        times = []
        for _ in range(args.repeat):
            t0 = time.perf_counter()
            res = solve(mesh, omega=omega, wave_direction=[0.0], rho=RHO, g=G, water_depth=depth, symmetry=sym,
                        diagnostics=diag)
            times.append((time.perf_counter() - t0) / len(omega))
        a33 = res.added_mass[:, 2, 2]
    elif args.solver == "capytaine":
        import capytaine as cpt

        if order:
            wedge = sector_mesh(mesh, order)
            cmesh = cpt.RotationSymmetricMesh(wedge=cpt.Mesh(vertices=np.array(wedge.vertices),
                                                             faces=np.array(wedge.faces)), n=order)
        elif planes:
            part = half_mesh(mesh, planes)  # the quarter (x > 0, y > 0) or the half
            cmesh = cpt.Mesh(vertices=np.array(part.vertices), faces=np.array(part.faces))
            if "xz" in planes:
                cmesh = cpt.ReflectionSymmetricMesh(half=cmesh, plane="xOz")
            if "yz" in planes:
                cmesh = cpt.ReflectionSymmetricMesh(half=cmesh, plane="yOz")
        else:
            cmesh = cpt.Mesh(vertices=np.array(mesh.vertices), faces=np.array(mesh.faces))
        body = cpt.FloatingBody(mesh=cmesh, dofs=cpt.rigid_body_dofs(rotation_center=(0, 0, 0)))
        solver = cpt.BEMSolver()
        cdepth = np.inf if args.depth == "inf" else depth

        def problems():
            ps = []
            for w in omega:
                ps += [cpt.RadiationProblem(body=body, radiating_dof=d, omega=w, rho=RHO, g=G, water_depth=cdepth)
                       for d in body.dofs]
                ps.append(cpt.DiffractionProblem(body=body, wave_direction=0.0, omega=w, rho=RHO, g=G,
                                                 water_depth=cdepth))
            return ps

        times = []
        for _ in range(args.repeat):
            t0 = time.perf_counter()
            results = solver.solve_all(problems(), progress_bar=False, _check_wavelength=False)
            times.append((time.perf_counter() - t0) / len(omega))
        ds = cpt.assemble_dataset(results)
        a33 = ds["added_mass"].sel(radiating_dof="Heave", influenced_dof="Heave").values
    elif args.solver == "lu":
        import scipy.linalg

        n = mesh.nb_faces
        rng = np.random.default_rng(0)
        a = rng.standard_normal((n, n)) + 1j * rng.standard_normal((n, n)) + n * np.eye(n)
        b = rng.standard_normal((n, 7)) + 0j
        times = []
        for _ in range(args.repeat):
            t0 = time.perf_counter()
            scipy.linalg.lu_solve(scipy.linalg.lu_factor(a), b)
            times.append(time.perf_counter() - t0)
        a33 = np.full(len(kas), np.nan)
    out["time"] = float(np.median(times))
    out["peak_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    out["solver_mb"] = out["peak_mb"] - base_mb  # above the interpreter, the libraries and their compiled code
    norm = RHO * 2.0 / 3.0 * np.pi
    if args.case == "hemisphere" and args.depth == "inf":
        out["a33_err"] = float(np.max(np.abs(np.asarray(a33) / norm / _hulme_a33(kas) - 1)))
    print("JSON" + json.dumps(out))
    return out


def run(solver, case, panels, depth, nfreq, repeat, symmetry="none", bare=False):
    cmd = [sys.executable, __file__, "--worker", solver, "--case", case, "--panels", str(panels), "--depth",
           str(depth), "--nfreq", str(nfreq), "--repeat", str(repeat), "--symmetry", symmetry] + (["--bare"] if bare else [])
    proc = subprocess.run(cmd, capture_output=True, text=True)
    for line in proc.stdout.splitlines():
        if line.startswith("JSON"):
            return json.loads(line[4:])
    msg = (proc.stderr.strip().splitlines() or ["failed"])[-1]
    return {"error": msg[:60]}


def _memory_model(memory: dict) -> None:
    """Fit MB+ = a (16 N^2 bytes) + b N over the sizes of each case solved by GMRES (N >= 1500; the
    LU below keeps a complex N x N matrix and its factors): a in complex N x N matrices (the
    floor: at most 2, plus O(N)), b in KB per panel (the Krylov basis, the allocator)."""
    rows = []
    for (case, depth, symmetry), points in memory.items():
        big = sorted({n: mb for n, mb in points if n >= 1500}.items())
        if len(big) < 2 or symmetry != "none":
            continue
        n = np.array([p[0] for p in big], dtype=float)
        mb = np.array([p[1] for p in big])
        design = np.stack([16.0 * n**2 / 2**20, n / 1024.0], axis=1)  # columns: complex N^2 in MB, N in KB
        (a, b), *_ = np.linalg.lstsq(design, mb, rcond=None)
        rows.append(f"  {case:<11}{depth:>6} N = {', '.join(str(int(v)) for v in n)}: "
                    f"a = {a:.2f} complex N x N matrices, b = {b:.1f} KB per panel")
    if rows:
        print("\nwavebody's peak memory above the baseline, MB+ = a (16 N^2 B) + b N (least squares, N >= 1500):")
        print("\n".join(rows))


def main(argv=None):
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--quick", action="store_true", help="one small case, 2 frequencies, 1 repeat")
    p.add_argument("--worker", choices=["wavebody", "capytaine", "lu"])
    p.add_argument("--case", default="hemisphere")
    p.add_argument("--panels", type=int, default=500)
    p.add_argument("--depth", default="inf")
    p.add_argument("--nfreq", type=int, default=10)
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--cases", default="hemisphere,cylinder,barge", help="comma-separated cases")
    p.add_argument("--sizes", default="500,2000", help="comma-separated panel counts")
    p.add_argument("--depths", default="inf,2", help="comma-separated water depths (m; a = 1 m), inf for deep")
    p.add_argument("--symmetry", default="none", choices=["none", "planes", "rotation"], help=argparse.SUPPRESS)
    p.add_argument("--bare", action="store_true",
                   help="also time wavebody without its validity diagnostics (diagnostics=False: the loads only, "
                        "Capytaine's outputs; no Kochin functions, no extra headings for Newman's relation): "
                        "columns 'bare s' and 'bare ratio'")
    p.add_argument("--symmetries", default="none,planes",
                   help="rows without symmetry ('none'), with the body's symmetry planes ('planes') and with its "
                        "rotational symmetry about the z axis ('rotation': hemisphere and cylinder, the latter "
                        "with polar end disks; Capytaine with RotationSymmetricMesh on the same sector)")
    args = p.parse_args(argv)
    if args.worker:
        worker(argparse.Namespace(**{**vars(args), "solver": args.worker}))
        return 0
    try:
        import capytaine  # noqa: F401
        have_cpt = True
    except ImportError:
        have_cpt = False
    if args.quick:
        cases = [("hemisphere", 300, "inf", "none"), ("hemisphere", 300, "inf", "planes")]
        nfreq, repeat = 2, 1
    else:
        sizes = [int(v) for v in args.sizes.split(",")]
        cases = [(c, n, d, y) for c in args.cases.split(",") for n in sizes for d in args.depths.split(",")
                 for y in args.symmetries.split(",")]
        nfreq, repeat = args.nfreq, args.repeat
    header = (f"{'case':<11}{'depth':>6}{'panels':>7}{'symmetry':>9} | {'wavebody s/freq':>15}{'MB':>7}{'MB+':>6} | "
              f"{'capytaine s/freq':>16}"
              f"{'MB':>7}{'MB+':>6} | {'ratio':>6} | {'2cN2 MB':>7} | {'LU floor s':>10}{'wb/LU':>6} | "
              f"{'a33 err wb':>10}{'a33 err cpt':>12}" + (f" | {'bare s':>7}{'bare ratio':>11}" if args.bare else ""))
    print(header)
    print("-" * len(header))
    times = {}
    memory = {}  # (case, depth, symmetry) -> [(panels, MB+)]
    for case, n, depth, symmetry in cases:
        wb = run("wavebody", case, n, depth, nfreq, repeat, symmetry)
        if wb.get("error") == "no symmetry":
            continue
        cp = run("capytaine", case, n, depth, nfreq, repeat, symmetry) if have_cpt else {"error": "n/a"}
        lu = run("lu", case, n, depth, nfreq, repeat)
        bare = run("wavebody", case, n, depth, nfreq, repeat, symmetry, bare=True) if args.bare else {}
        f = lambda d, k, fmt: (format(d[k], fmt) if k in d else "n/a")  # noqa: E731
        ratio = f"{wb['time'] / cp['time']:.2f}" if "time" in wb and "time" in cp else "n/a"
        over = f"{wb['time'] / lu['time']:.1f}" if "time" in wb and "time" in lu else "n/a"
        bare_ratio = f"{bare['time'] / cp['time']:.2f}" if "time" in bare and "time" in cp else "n/a"
        budget = 32.0 * wb.get("panels", n) ** 2 / 2**20  # two complex N x N matrices
        print(f"{case:<11}{depth:>6}{wb.get('panels', n):>7}{wb.get('planes', symmetry):>9} | {f(wb, 'time', '.3f'):>15}"
              f"{f(wb, 'peak_mb', '.0f'):>7}{f(wb, 'solver_mb', '.0f'):>6} | "
              f"{f(cp, 'time', '.3f'):>16}{f(cp, 'peak_mb', '.0f'):>7}{f(cp, 'solver_mb', '.0f'):>6} | {ratio:>6} | "
              f"{budget:>7.0f} | {f(lu, 'time', '.3f'):>10}"
              f"{over:>6} | {f(wb, 'a33_err', '.2%'):>10}{f(cp, 'a33_err', '.2%'):>12}"
              + (f" | {f(bare, 'time', '.3f'):>7}{bare_ratio:>11}" if args.bare else ""))
        times[(case, n, symmetry, depth)] = wb.get("time")
        if "solver_mb" in wb:
            memory.setdefault((case, depth, wb.get("planes", symmetry)), []).append((wb["panels"], wb["solver_mb"]))
        if "error" in wb:
            print("  wavebody failed:", wb["error"])
        if "error" in cp and cp["error"] != "n/a":
            print("  capytaine failed:", cp["error"])
    _memory_model(memory)
    finite = [(key, t) for key, t in times.items() if key[3] != "inf" and t]
    if finite:
        print("\nwavebody, finite depth over deep water on the same mesh (s/freq ratio):")
        for (case, n, symmetry, depth), t in finite:
            deep = times.get((case, n, symmetry, "inf"))
            if deep:
                print(f"  {case:<11}{n:>6} {symmetry:<9} h = {depth}: {t / deep:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
