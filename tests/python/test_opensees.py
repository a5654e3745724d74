"""OpenSees (OpenSeesPy from PyPI) as a peer for a user's own bridge: the same plane frame files
built in OpenSees give vbi's frequencies, and a moving load over the modes OpenSees exports
(scripts/opensees-modes.py), stepped by vbi's FMUs, gives OpenSees's own moving-load history.
OpenSees runs in a subprocess with its wheel's BLAS and LAPACK on LD_LIBRARY_PATH; a missing
openseespy fails these tests."""
import json
import os
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]
HERE = pathlib.Path(__file__).resolve().parent
VBI = os.environ.get("VBI_BIN", str(ROOT / "target" / "release" / "vbi"))


def opensees_env():
    """The environment with openseespy's bundled libraries on LD_LIBRARY_PATH."""
    import importlib.util

    spec = importlib.util.find_spec("openseespylinux")
    assert spec is not None, "openseespy is not installed (pip install openseespy)"
    lib = pathlib.Path(spec.origin).parent / "lib"
    env = dict(os.environ)
    env["LD_LIBRARY_PATH"] = f"{lib}:{env.get('LD_LIBRARY_PATH', '')}"
    return env


def opensees(*args):
    out = subprocess.run([sys.executable, *map(str, args)], env=opensees_env(), capture_output=True, text=True, timeout=600)
    assert out.returncode == 0, out.stderr + out.stdout
    return out.stdout


def vbi(*args):
    out = subprocess.run([VBI, *map(str, args)], capture_output=True, text=True, timeout=600, cwd=ROOT)
    assert out.returncode == 0, out.stderr
    return out.stdout


def test_opensees_gives_the_frequencies_of_vbi_modes(tmp_path):
    # The continuous girder and the 2D arch of App. M, from the same frame files: the same
    # Euler-Bernoulli elements with consistent mass, so the same frequencies to rounding (0.1 %
    # asked).
    for frame, scenario in [
        ("continuous-3span.toml", "virm6-1dof-continuous-3span.toml"),
        ("kuilenburg-arch2d.toml", "virm6-1dof-arch2d.toml"),
    ]:
        exported = tmp_path / f"{frame}.json"
        opensees(ROOT / "scripts" / "opensees-modes.py", ROOT / "scenarios" / "frames" / frame, exported, "--count", 12)
        theirs = [m["frequency_hz"] for m in json.loads(exported.read_text())["modes"]]
        ours = json.loads(vbi("modes", f"scenarios/{scenario}", "--count", 12, "--json"))["frequencies_hz"]
        for n, (a, b) in enumerate(zip(theirs, ours)):
            assert abs(a - b) <= 1e-3 * b, f"{frame} mode {n + 1}: OpenSees {a} Hz, vbi {b} Hz"
    # OpenSees's modes are mass-normalised: the girder's first (the spans in opposition, each a
    # sine) peaks at sqrt(2 / (3 m L)).
    first = json.loads((tmp_path / "continuous-3span.toml.json").read_text())["modes"][0]["shape"]
    peak = max(abs(v) for v in first)
    assert abs(peak - (2 / (3 * 12000.0 * 20.0)) ** 0.5) < 1e-3 * peak


def passage_against_opensees(tmp_path, frame, count, speed, points, nodes):
    """vbi's FMUs on the lowest `count` OpenSees modes of `frame` under 100 kN at `speed` (m/s),
    against OpenSees's Newmark history of the full model at 1 ms (loads spread on the nodes): the
    largest difference and the peak of each point's deflection."""
    modes = tmp_path / f"{frame}.json"
    opensees(ROOT / "scripts" / "opensees-modes.py", ROOT / "scenarios" / "frames" / frame, modes, "--count", count)
    scenario = tmp_path / f"{frame}-passage.toml"
    scenario.write_text(
        f'[bridge]\nmodel = "modes"\nmodes_file = "{modes.name}"\npoints = [{", ".join(map(str, points))}]\n\n'
        f"[train]\nspeed = {speed}\n[[train.force]]\nforce = 1e5\n\n[run]\nstep = 0.001\ngravity = 0.0\n"
    )
    csv = tmp_path / f"{frame}.csv"
    vbi("run", scenario, "--quiet", "--out", csv)
    lines = csv.read_text().splitlines()
    header = lines[0].split(",")
    rows = [[float(v) for v in line.split(",")] for line in lines[1:]]
    history = json.loads(
        opensees(HERE / "opensees_passage.py", ROOT / "scenarios" / "frames" / frame, 1e5, speed, 0.001, *nodes)
    )
    results = []
    for j in range(len(points)):
        k = header.index(f"bridge.point[{j + 1}].u")
        ours = {round(r[0], 6): r[k] for r in rows}
        pairs = [(ours[round(t, 6)], u[j]) for t, u in zip(history["time"], history["u"]) if round(t, 6) in ours]
        assert len(pairs) > 1500, len(pairs)
        results.append((max(abs(a - b) for a, b in pairs), max(abs(b) for _, b in pairs)))
    return results


def test_a_moving_load_over_imported_opensees_modes_gives_opensees_history(tmp_path):
    # 100 kN at 30 m/s over the continuous girder (vbi on its 40 lowest OpenSees modes, to 240 Hz)
    # and over the 2D arch (60 modes): each point's deflection within 1 % of its peak.
    cases = [
        ("continuous-3span.toml", 40, [10.0, 30.0], [10, 30]),
        ("kuilenburg-arch2d.toml", 60, [38.605, 77.21], [35, 70]),
    ]
    for frame, count, points, nodes in cases:
        for k, (worst, peak) in enumerate(passage_against_opensees(tmp_path, frame, count, 30.0, points, nodes)):
            print(f"{frame} point {k + 1}: {worst:.3e} m against a peak of {peak:.3e} m ({worst / peak:.2%})")
            assert peak > 1e-4, peak
            assert worst <= 0.01 * peak, f"{frame} point {k + 1}: {worst:.3e} m against a peak of {peak:.3e} m"
