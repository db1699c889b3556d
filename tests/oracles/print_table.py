"""Print nondimensional added mass and damping of the truncated cylinder.

Run from the repository root:  .venv/bin/python -m tests.oracles.print_table
"""

import math

from .truncated_cylinder import radiation_coefficients

RHO, G = 1025.0, 9.81
A, T = 1.0, 0.5
DEPTHS = (1.0, 2.0, 10.0)
NUS = (0.1, 0.2, 0.4, 0.6, 0.8, 1.0, 1.5, 2.0, 2.5, 3.0)


def main():
    cols = ("A11", "A33", "A55", "A15", "B11", "B33", "B55", "B15")
    power = {"11": 3, "33": 3, "55": 5, "15": 4}
    print(f"truncated cylinder a = {A}, T = {T}; A_ij / (rho a^p), B_ij / (rho omega a^p),"
          " p = 3 (11, 33), 4 (15), 5 (55); moments about (0,0,0), n5 = z n_x - x n_z")
    for h in DEPTHS:
        print(f"\nh/a = {h / A:g}  (h - T = {h - T:g})")
        print(f"{'Ka':>5} {'k0a':>8} " + " ".join(f"{c:>9}" for c in cols))
        for nu in NUS:
            om = math.sqrt(nu * G / A)
            r = radiation_coefficients(A, T, h, om, rho=RHO, g=G)
            vals = []
            for c in cols:
                nd = RHO * A ** power[c[1:]]
                if c[0] == "B":
                    nd *= om
                vals.append(r[c] / nd)
            print(f"{nu:5.2f} {r['k0'] * A:8.5f} " + " ".join(f"{x:9.5f}" for x in vals))


if __name__ == "__main__":
    main()
