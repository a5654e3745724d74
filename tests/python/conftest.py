"""Fixtures: FMUs packaged by `vbi fmu` for scenarios written here."""
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]

BEAM = """
[bridge]
length = 25.0
E = 2.87e9
I = 2.8869925658333333
mass_per_length = 2303.0
modes = 10
damping_ratio = {damping}
"""

SINGLE_MASS = BEAM + """
[train]
speed = 27.78
[[train.vehicle]]
mass = 5750.0
stiffness = 1.595e6
[run]
step = 0.001
end = 1.8
"""

ROUGH_MASS = BEAM + """
[train]
speed = 27.78
[[train.vehicle]]
mass = 5750.0
stiffness = 1.595e6
damping = 19152.0
[run]
step = 0.001
[track]
irregularity = "harmonic"
wavelength = 20.0
amplitude = 0.002
run_in = 1000.0
"""

VIRM6 = BEAM + """
[train]
speed_kmh = 125.0
model = "{model}"
preset = "virm6"
[run]
step = 0.001
"""


def vbi_command():
    exe = os.environ.get("VBI_BIN")
    return [exe] if exe else ["cargo", "run", "--quiet", "--"]


def package(tmp: Path, name: str, text: str) -> dict:
    """Writes the scenario and runs `vbi fmu` on it; returns the paths of both FMUs."""
    folder = tmp / name
    folder.mkdir(parents=True, exist_ok=True)
    scenario = folder / "scenario.toml"
    scenario.write_text(text)
    subprocess.run(vbi_command() + ["fmu", str(scenario), "--out", str(folder)], check=True, cwd=ROOT)
    return {"Vehicle": str(folder / "Vehicle.fmu"), "Bridge": str(folder / "Bridge.fmu"), "folder": folder}


@pytest.fixture(scope="session")
def fmus(tmp_path_factory):
    """FMUs for the thesis's single-mass case, an undamped and a damped beam, and the VIRM-6 models."""
    tmp = tmp_path_factory.mktemp("fmus")
    return {
        "single": package(tmp, "single", SINGLE_MASS.format(damping=0.0)),
        "damped": package(tmp, "damped", SINGLE_MASS.format(damping=0.05)),
        "1dof": package(tmp, "1dof", VIRM6.format(damping=0.0, model="1dof")),
        "2dof": package(tmp, "2dof", VIRM6.format(damping=0.0, model="2dof")),
        "coach": package(tmp, "coach", VIRM6.format(damping=0.0, model="coach")),
        "axles": package(tmp, "axles", VIRM6.format(damping=0.0, model="coach-axles")),
        "rough": package(tmp, "rough", ROUGH_MASS.format(damping=0.0)),
    }
