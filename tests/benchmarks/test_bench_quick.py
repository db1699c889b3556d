"""The benchmark script runs (quick mode), so that it never rots; timings are not asserted."""

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_quick_benchmark_prints_a_table():
    proc = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "bench_solver.py"), "--quick"],
                          capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr
    lines = [ln for ln in proc.stdout.splitlines() if ln.startswith("hemisphere")]
    assert len(lines) == 2, proc.stdout  # without and with the symmetry planes
    assert "xz+yz" in lines[1]
    assert "failed" not in proc.stdout
    for line in lines:
        cells = [c.strip() for c in line.split("|")]
        assert float(cells[1].split()[0]) > 0
        # the accuracy column is measured: a33 error against Hulme at about 300 panels is a few percent
        assert float(cells[-1].split()[0].rstrip("%")) < 5.0
