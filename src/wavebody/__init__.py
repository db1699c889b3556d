"""wavebody: linear wave interaction with large floating and submerged bodies (panel method).

Importing the package sets ``OMP_WAIT_POLICY=PASSIVE`` unless the environment already sets it:
numba's OpenMP threads then sleep between the parallel kernels instead of spinning on both
cores for a while after each one, which would slow the numpy and LAPACK work that follows
(measured: 17 % per frequency on a rotation-symmetric cylinder of 1924 panels). It must be set
before the OpenMP runtime starts, i.e. before numba first runs a parallel kernel.
"""

import os

os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")

__version__ = "0.1.0"
