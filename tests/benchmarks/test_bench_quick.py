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
    assert len(lines) == 1, proc.stdout
    cells = [c.strip() for c in lines[0].split("|")]
    wavebody_time = float(cells[1].split()[0])
    assert wavebody_time > 0
    assert "failed" not in proc.stdout
    # the accuracy column is measured: a33 error against Hulme at about 300 panels is a few percent
    assert float(cells[-1].split()[0].rstrip("%")) < 5.0
