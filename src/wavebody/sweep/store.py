"""The per-frequency store of a sweep: each frequency's results on disk as soon as they exist.

A store is a folder (by convention ``<output>/results.partial``) holding

- ``fingerprint.json``: what the results depend on (a SHA-256 of the mesh, the solver options
  and frequencies, the wavebody version), so that a changed case is never resumed;
- ``omega_<index>.json``: one file per solved frequency (its index in the sweep), with the
  one-frequency :class:`~wavebody.bem.results.RawResults` of
  :func:`wavebody.sweep.combine.frequency_parts`.

Every file is written atomically (a temporary file, then a rename: the io package's writer), so an
interrupted run (Ctrl-C, a killed process) leaves only complete files. Numbers are stored as JSON
with Python's shortest round-trip representation of float64, so reading them back gives the same
bits: a resumed sweep equals an uninterrupted one.

Example
-------
>>> import tempfile, pathlib
>>> import numpy as np
>>> from wavebody.bem.results import RawResults
>>> from wavebody.sweep.store import FrequencyStore
>>> n = np.full((1, 1, 1), np.nan + 0j)
>>> part = RawResults(omega=np.array([1.5]), wave_direction=np.array([0.0]), dofs=("Heave",),
...                   added_mass=np.full((1, 1, 1), 1 / 3), radiation_damping=np.zeros((1, 1, 1)),
...                   froude_krylov_force=n, diffraction_force=n, haskind_excitation_force=n,
...                   rho=1025.0, g=9.81, water_depth=np.inf, rotation_center=np.zeros(3), nb_panels=10)
>>> with tempfile.TemporaryDirectory() as tmp:
...     store = FrequencyStore(pathlib.Path(tmp) / "results.partial", {"settings": {"omega": [1.0, 1.5]}})
...     _ = store.save(1, part)
...     back = store.load(1)
...     done = store.completed()
>>> done, float(back.added_mass[0, 0, 0]) == 1 / 3
([1], True)
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import logging
import math
import os
import re
import shutil
import warnings
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

import wavebody
from wavebody.bem.results import RawResults
from wavebody.errors import WavebodyError, WavebodyWarning
from wavebody.io._atomic import _atomic_write_text
from wavebody.mesh.mesh import Mesh

logger = logging.getLogger(__name__)

__all__ = ["FrequencyStore", "ResumeError", "sweep_fingerprint", "mesh_digest", "FINGERPRINT_FILE"]

FINGERPRINT_FILE = "fingerprint.json"
_FORMAT = "wavebody frequency store"
_VERSION = 1
_RECORD = re.compile(r"^omega_(\d+)\.json$")
# options of solve() that do not change its results
_NOT_RESULTS = ("progress", "check")


class ResumeError(WavebodyError):
    """A sweep cannot be resumed from a store (written for another case, or unreadable)."""


# ------------------------------------------------------------------------------ fingerprint
def mesh_digest(mesh: Mesh) -> str:
    """SHA-256 (hex) of the mesh's vertex coordinates (float64) and panel indices (int64)."""
    h = hashlib.sha256()
    h.update(np.ascontiguousarray(mesh.vertices, dtype="<f8").tobytes())
    h.update(np.ascontiguousarray(mesh.faces, dtype="<i8").tobytes())
    return h.hexdigest()


def _plain(value: Any) -> Any:
    """JSON-ready copy: arrays and tuples become lists, numpy scalars Python numbers."""
    if isinstance(value, Mapping):
        return {str(k): _plain(v) for k, v in value.items()}
    if dataclasses.is_dataclass(value) and not isinstance(value, type):  # a field request: every value
        return _plain({f.name: getattr(value, f.name) for f in dataclasses.fields(value)})
    if isinstance(value, np.ndarray):
        return _plain(value.tolist())
    if isinstance(value, (list, tuple)):
        return [_plain(v) for v in value]
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, (int, np.integer)):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return float(value)
    if value is None or isinstance(value, str):
        return value
    return str(value)


def sweep_fingerprint(mesh: Mesh, solve_kwargs: Mapping[str, Any]) -> dict[str, Any]:
    """What the results of a sweep depend on, in a form that survives a JSON round trip.

    Parameters
    ----------
    mesh : Mesh
        The hull given to the solver.
    solve_kwargs : mapping
        The keyword arguments of :func:`wavebody.sweep.driver.solve` for the whole sweep
        (``omega`` included); ``progress`` and ``check`` are left out.

    Returns
    -------
    dict
        ``{"mesh_sha256", "nb_panels", "wavebody", "settings"}``.
    """
    settings = {k: v for k, v in solve_kwargs.items() if k not in _NOT_RESULTS}
    out = {"mesh_sha256": mesh_digest(mesh), "nb_panels": int(mesh.nb_faces), "wavebody": wavebody.__version__,
           "settings": _plain(settings)}
    return json.loads(json.dumps(out))


def _differences(stored: Mapping[str, Any], wanted: Mapping[str, Any]) -> list[str]:
    """Names of what differs between two fingerprints ("the mesh", "omega", ...)."""
    out = []
    if stored.get("mesh_sha256") != wanted.get("mesh_sha256"):
        out.append("the mesh")
    if stored.get("wavebody") != wanted.get("wavebody"):
        out.append(f"the wavebody version ({stored.get('wavebody')} -> {wanted.get('wavebody')})")
    a, b = stored.get("settings", {}), wanted.get("settings", {})
    if not isinstance(a, Mapping):
        a = {}
    for key in list(b) + [k for k in a if k not in b]:
        if _plain(a.get(key)) != _plain(b.get(key)):
            out.append(key)
    return out


# ------------------------------------------------------------------------------ array encoding
def _encode(value: Any) -> Any:
    if value is None:
        return None
    arr = np.asarray(value)
    if arr.dtype.kind == "c":
        return {"dtype": "complex", "shape": list(arr.shape), "re": arr.real.ravel().tolist(),
                "im": arr.imag.ravel().tolist()}
    if arr.dtype.kind == "b":
        return {"dtype": "bool", "shape": list(arr.shape), "data": arr.ravel().tolist()}
    if arr.dtype.kind in "iu":
        return {"dtype": "int", "shape": list(arr.shape), "data": arr.ravel().tolist()}
    return {"dtype": "float", "shape": list(arr.shape), "data": arr.astype(float).ravel().tolist()}


def _decode(item: Any) -> np.ndarray | None:
    if item is None:
        return None
    shape = tuple(item["shape"])
    kind = item["dtype"]
    if kind == "complex":
        re_ = np.array(item["re"], dtype=float)
        im_ = np.array(item["im"], dtype=float)
        out = np.empty(re_.shape, dtype=complex)
        out.real, out.imag = re_, im_
        return out.reshape(shape)
    dtype = {"bool": bool, "int": np.int64, "float": float}[kind]
    return np.array(item["data"], dtype=dtype).reshape(shape)


_ARRAYS = ("omega", "wave_direction", "added_mass", "radiation_damping", "froude_krylov_force", "diffraction_force",
           "haskind_excitation_force", "rotation_center", "kochin_theta", "kochin_radiation", "kochin_diffraction",
           "far_field_damping", "newman_damping", "irregular_wavenumbers", "lid_used", "field_points",
           "field_inside", "field_potential", "field_gradient", "waterline_points", "waterline_potential",
           "panel_corners", "panel_potential")
_SCALARS = ("rho", "g", "water_depth", "body_size", "panel_size")


def _record(part: RawResults) -> dict[str, Any]:
    record: dict[str, Any] = {name: _encode(getattr(part, name)) for name in _ARRAYS}
    record.update({name: float(getattr(part, name)) for name in _SCALARS})
    record["dofs"] = list(part.dofs)
    record["nb_panels"] = int(part.nb_panels)
    record["settings"] = _plain(part.settings)
    return record


def _from_record(record: Mapping[str, Any]) -> RawResults:
    kwargs: dict[str, Any] = {name: _decode(record.get(name)) for name in _ARRAYS}
    for name in ("kochin_theta", "irregular_wavenumbers"):
        if kwargs[name] is None:
            kwargs[name] = np.zeros(0)
    kwargs.update({name: float(record[name]) for name in _SCALARS})
    kwargs["dofs"] = tuple(record["dofs"])
    kwargs["nb_panels"] = int(record["nb_panels"])
    kwargs["settings"] = dict(record["settings"])
    return RawResults(**kwargs)


# ------------------------------------------------------------------------------ the store
class FrequencyStore:
    """The folder where a sweep keeps each frequency's results (see the module docstring).

    Nothing is created until the first :meth:`save`.

    Parameters
    ----------
    directory : path-like
        The store's folder, e.g. ``<output>/results.partial``.
    fingerprint : mapping
        What the results depend on (:func:`sweep_fingerprint`); ``fingerprint["settings"]["omega"]``
        (rad/s), when present, lists the sweep's frequencies by index.
    """

    def __init__(self, directory: str | os.PathLike[str], fingerprint: Mapping[str, Any]) -> None:
        self.directory = Path(directory)
        self.fingerprint = json.loads(json.dumps(_plain(fingerprint)))

    def __repr__(self) -> str:
        return f"FrequencyStore({str(self.directory)!r})"

    # -------------------------------------------------------------- state
    def exists(self) -> bool:
        """Whether there is a store of an earlier, unfinished run: the folder with something in it
        besides temporary files (or something else in its place)."""
        if not self.directory.is_dir():
            return self.directory.exists()
        return any(not entry.name.startswith(".") for entry in self.directory.iterdir())

    def stored_fingerprint(self) -> dict[str, Any] | None:
        """The fingerprint on disk, or None when there is none (or it cannot be read)."""
        path = self.directory / FINGERPRINT_FILE
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
        except (OSError, ValueError):
            return None
        if not isinstance(data, Mapping) or data.get("format") != _FORMAT:
            return None
        return dict(data.get("fingerprint", {}))

    def differences(self) -> list[str]:
        """What differs between the store on disk and this sweep (empty when they match)."""
        stored = self.stored_fingerprint()
        if stored is None:
            return ["the fingerprint (missing or unreadable)"]
        return _differences(stored, self.fingerprint)

    def check(self) -> None:
        """Raise :class:`ResumeError` unless the store on disk was written for this very sweep."""
        if not self.exists():
            return
        if not self.directory.is_dir():
            raise ResumeError(f"{self.directory} is not a folder of stored frequencies; move it away")
        changed = self.differences()
        if changed:
            raise ResumeError(
                f"cannot resume from {self.directory}: it was written for a different case "
                f"(changed: {', '.join(changed)}); delete that folder to start the sweep again")

    def completed(self) -> list[int]:
        """Sorted indices of the frequencies stored (readable or not)."""
        if not self.directory.is_dir():
            return []
        out = []
        for entry in self.directory.iterdir():
            match = _RECORD.match(entry.name)
            if match and entry.is_file():
                out.append(int(match.group(1)))
        return sorted(out)

    # -------------------------------------------------------------- records
    def _path(self, index: int) -> Path:
        return self.directory / f"omega_{int(index):04d}.json"

    def _expected_omega(self, index: int) -> float | None:
        omega = self.fingerprint.get("settings", {}).get("omega")
        if isinstance(omega, list) and 0 <= index < len(omega):
            return float(omega[index])
        return None

    def save(self, index: int, part: RawResults) -> Path:
        """Keep the one-frequency results ``part`` as frequency ``index`` of the sweep.

        Creates the folder and its fingerprint on the first call; each file is written
        atomically.

        Raises
        ------
        WavebodyError
            If ``part`` does not hold exactly one frequency, or a file cannot be written.
        """
        if len(part.omega) != 1:
            raise WavebodyError(f"a stored record holds one frequency, got {len(part.omega)}")
        try:
            self.directory.mkdir(parents=True, exist_ok=True)
            fingerprint = self.directory / FINGERPRINT_FILE
            if not fingerprint.is_file():
                _atomic_write_text(fingerprint, json.dumps({"format": _FORMAT, "version": _VERSION,
                                                            "fingerprint": self.fingerprint}, indent=1) + "\n")
            path = self._path(index)
            _atomic_write_text(path, json.dumps({"format": _FORMAT, "version": _VERSION, "index": int(index),
                                                 "results": _record(part)}) + "\n")
        except OSError as exc:
            raise WavebodyError(f"cannot keep the results of omega = {float(part.omega[0]):.6g} rad/s in "
                                f"{self.directory}: {exc.strerror or exc}") from exc
        logger.debug("stored frequency %d in %s", index, path)
        return path

    def load(self, index: int) -> RawResults:
        """The one-frequency results stored as frequency ``index``.

        Raises
        ------
        ResumeError
            If the file is missing, unreadable, or holds another frequency than the sweep's.
        """
        path = self._path(index)
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
            part = _from_record(data["results"])
        except (OSError, ValueError, KeyError, TypeError) as exc:
            raise ResumeError(f"{path}: not a readable stored frequency ({exc})") from exc
        expected = self._expected_omega(index)
        got = float(part.omega[0])
        if expected is not None and not (got == expected or (math.isnan(got) and math.isnan(expected))):
            raise ResumeError(f"{path}: holds omega = {got:.6g} rad/s, the sweep's frequency {index} is "
                              f"{expected:.6g} rad/s")
        return part

    def load_valid(self) -> dict[int, RawResults]:
        """Every readable stored frequency, by index; unreadable files are dropped with a warning
        (they are solved again)."""
        out: dict[int, RawResults] = {}
        bad = []
        for index in self.completed():
            try:
                out[index] = self.load(index)
            except ResumeError as exc:
                bad.append(str(exc))
                try:
                    self._path(index).unlink()
                except OSError:
                    pass
        if bad:
            warnings.warn(f"{len(bad)} stored frequenc{'y' if len(bad) == 1 else 'ies'} could not be read and "
                          f"will be solved again: {'; '.join(bad)}", WavebodyWarning, stacklevel=2)
        return out

    def remove(self) -> None:
        """Delete the folder and everything in it (once the final files are written)."""
        if self.directory.is_dir():
            shutil.rmtree(self.directory)

