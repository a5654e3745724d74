"""vbi from Python: vehicle-bridge interaction by FMI co-simulation.

    import vbi
    run = vbi.run("scenarios/virm6-coach-arch2d.toml", step=0.0005)
    vbi.comfort(run["vehicle.body[1].a"], dt=0.0005)

Every function calls the same Rust code as the `vbi` command line, so a run here gives the numbers
of `vbi run`'s CSV bit for bit. Columns come back as NumPy arrays, in a pandas DataFrame when pandas
is installed (``frame=False`` asks for a dict of arrays). A refusal raises ``vbi.VbiError`` with the
command line's message.
"""

import json
import os
import pathlib
import sys

import numpy as np

from . import _vbi
from ._vbi import VbiError, __version__

__all__ = ["VbiError", "Study", "check", "comfort", "cosim", "modes", "reference", "run", "__version__"]


def _use_libraries():
    """Points vbi at the FMU libraries: the wheel's own copies, else the source tree's build."""
    if os.environ.get("VBI_FMU_LIB_DIR"):
        return
    bundled = pathlib.Path(__file__).with_name("_libs")
    if bundled.is_dir():
        os.environ["VBI_FMU_LIB_DIR"] = str(bundled)
        return
    built = _vbi.source_libraries()
    if built:
        os.environ["VBI_FMU_LIB_DIR"] = built


_use_libraries()


def _toml_value(value):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float, np.integer, np.floating)):
        return repr(float(value)) if isinstance(value, (float, np.floating)) else str(int(value))
    if isinstance(value, str):
        return json.dumps(value)
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(v) for v in value) + "]"
    raise VbiError(f"a run option must be a number, a bool, a string or a list, got {value!r}")


def _options(options):
    """`[run]` keys as TOML text (``step=0.0005`` becomes ``step = 0.0005``)."""
    return "\n".join(f"{key} = {_toml_value(value)}" for key, value in options.items())


def _pandas():
    try:
        import pandas
    except ImportError:
        return None
    return pandas


def _names(variables):
    """Variable names: one name, or a list of them."""
    if variables is None:
        return []
    if isinstance(variables, str):
        return [variables]
    return [str(v) for v in variables]


def _table(columns, frame):
    names, data = columns
    arrays = {name: np.frombuffer(bytes_, dtype="<f8") for name, bytes_ in zip(names, data)}
    pandas = _pandas() if frame is not False else None
    if frame is True and pandas is None:
        raise VbiError("frame=True needs pandas: pip install pandas")
    return pandas.DataFrame(arrays) if pandas is not None else arrays


def run(scenario, *, variables=None, every=1, frame=None, **options):
    """`vbi run SCENARIO`: the co-simulation of a scenario file through Vehicle.fmu and Bridge.fmu.

    options are `[run]` keys (``step=0.0005``, ``coupling="implicit"``, ``first="vehicle"``, …), laid
    over the file's as the command line's options are. `variables` names the recorded columns
    (default: the contract set); every `every`-th step is recorded.
    """
    columns = _vbi.run(os.fspath(scenario), _options(options), _names(variables), every)
    return _table(columns, frame)


def check(scenario, **options):
    """`vbi check SCENARIO`: what would run, or VbiError with `vbi run`'s refusal."""
    return _vbi.check(os.fspath(scenario), _options(options))


def reference(scenario, *, frame=None):
    """`vbi reference SCENARIO`: the independent reference solution (beams and imported modes)."""
    return _table(_vbi.reference(os.fspath(scenario)), frame)


def modes(scenario, *, count=None, max_frequency=None):
    """`vbi modes SCENARIO`: frequencies (Hz), kinds and effective vertical masses (kg)."""
    table = json.loads(_vbi.modes(os.fspath(scenario), count, max_frequency))
    masses = [np.nan if m is None else m for m in table["effective_vertical_mass_kg"]]
    return {
        "frequency_hz": np.asarray(table["frequencies_hz"], dtype=float),
        "kind": list(table["kinds"]),
        "effective_vertical_mass_kg": np.asarray(masses, dtype=float),
    }


def comfort(signal, dt):
    """`vbi comfort` of one vertical acceleration (m/s²) sampled every `dt` s: peak, RMS, Wb and Wk
    RMS, VDV, MTVV, crest factor, EN 12299's a_ZP95 and N_MV, and the verdicts of EN 1990 A2, ISO
    2631-1 and EN 12299."""
    if signal is None or np.ndim(signal) != 1:
        raise TypeError("signal: a one-dimensional sequence of accelerations, m/s²")
    values = np.ascontiguousarray(signal, dtype=float).tolist()
    return json.loads(_vbi.comfort(values, float(dt)))


def cosim(fmus, connections, end, *, start=0.0, variables=None, every=1, frame=None, **settings):
    """Couples any FMI 2.0 Co-Simulation FMUs with vbi's master.

    fmus: {instance name: path to the .fmu}, in the system's order; connections: [("a.y", "b.u"), …]
    from an output to an input; end and start: s (start ≤ 0 in whole steps). settings are `[run]` keys:
    ``step``, ``coupling`` ("jacobi", "gauss-seidel", "implicit"), ``order`` (Gauss–Seidel's order by
    instance name), ``extrapolation``, ``acceleration`` ("constant", "aitken", "iqn-ils"),
    ``interface_jacobian``, ``tolerance``, ``max_iterations``, …. Records `variables` ("a.y"; every
    output of every FMU by default).
    """
    pairs = [(str(name), os.fspath(path)) for name, path in dict(fmus).items()]
    links = [(str(a), str(b)) for a, b in connections]
    columns = _vbi.cosim(pairs, links, float(end), _options(settings), _names(variables), float(start), every)
    return _table(columns, frame)


class Study:
    """A parameter study of a scenario (`vbi sweep`) on all cores, with progress in a notebook.

        study = vbi.Study("scenarios/virm6-coach-arch2d.toml")
        cases = study.speeds(80, 200, 10)          # a DataFrame with pandas, else a list of dicts
    """

    def __init__(self, scenario):
        self.scenario = os.fspath(scenario)

    def _run(self, parameter, values, progress, frame):
        bar = _progress(progress)
        try:
            cases = json.loads(_vbi.sweep(self.scenario, parameter, values, bar.update))
        finally:
            bar.close()
        rows = [
            {
                "value": c["value"],
                "peak": c["peak"],
                "governing": c["governing"],
                "wb_rms": c["wb_rms"],
                "midspan_peak": c["midspan_peak"],
            }
            for c in cases
        ]
        pandas = _pandas() if frame is not False else None
        if frame is True and pandas is None:
            raise VbiError("frame=True needs pandas: pip install pandas")
        if pandas is not None:
            return pandas.DataFrame(rows).rename(columns={"value": parameter})
        return cases

    def speeds(self, low, high, step, *, progress=True, frame=None):
        """Speeds from `low` to `high` km/h in steps of `step` (thesis Fig. 3.18)."""
        return self._run("speed_kmh", f"{low}:{high}:{step}", progress, frame)

    def damping(self, low, high, step, *, which="both", progress=True, frame=None):
        """Suspension damping ratios (of critical): ``which`` is "primary", "secondary" or "both"."""
        parameter = {"primary": "primary_damping", "secondary": "secondary_damping", "both": "damping"}.get(which)
        if parameter is None:
            raise VbiError(f"which = {which!r}: primary, secondary or both")
        return self._run(parameter, f"{low}:{high}:{step}", progress, frame)

    def seeds(self, first, last, *, progress=True, frame=None):
        """A Monte Carlo study over the random rail's seeds `first` to `last`."""
        return self._run("seed", f"{first}:{last}", progress, frame)


class _Quiet:
    def update(self, done, total):
        pass

    def close(self):
        pass


class _Text:
    """Progress as one line on standard error, where tqdm is not installed."""

    def update(self, done, total):
        sys.stderr.write(f"\r{done}/{total} cases")
        sys.stderr.flush()

    def close(self):
        sys.stderr.write("\n")


class _Tqdm:
    def __init__(self, tqdm):
        self.tqdm, self.bar = tqdm, None

    def update(self, done, total):
        if self.bar is None:
            self.bar = self.tqdm(total=total, unit="case")
        self.bar.n = done
        self.bar.refresh()

    def close(self):
        if self.bar is not None:
            self.bar.close()


def _progress(wanted):
    if not wanted:
        return _Quiet()
    try:
        from tqdm.auto import tqdm
    except ImportError:
        return _Text()
    return _Tqdm(tqdm)
