"""Linear (Airy) waves: the dispersion relation and incident wave fields (pure numpy).

Example
-------
>>> from wavebody.waves import wavenumber
>>> round(float(wavenumber(1.0, water_depth=float("inf"), g=9.81)), 6)
0.101937
"""

from wavebody.waves.dispersion import wavenumber

__all__ = ["wavenumber"]
