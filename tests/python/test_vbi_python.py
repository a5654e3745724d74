"""The Python package `vbi` (the wheel scripts/test builds with maturin and installs into .venv)
against the command line: the same numbers bit for bit, the same refusals, and vbi's master
coupling FMUs that fmpy could only run one by one."""
import csv
import json
import os
import subprocess
import sys
import xml.etree.ElementTree as ElementTree
import zipfile
from pathlib import Path

import numpy as np
import pytest

import vbi
from conftest import ROOT, vbi_command

DEMO = ROOT / "scenarios" / "demo.toml"


def cli(*args, cwd=ROOT):
    """The command line, with its own FMU libraries (not the wheel's, which `import vbi` points to)."""
    env = {k: v for k, v in os.environ.items() if k != "VBI_FMU_LIB_DIR"}
    return subprocess.run(vbi_command() + [str(a) for a in args], cwd=cwd, capture_output=True, text=True, env=env)


def test_the_wheel_carries_its_fmu_libraries():
    libs = Path(vbi.__file__).with_name("_libs")
    assert sorted(p.name for p in libs.iterdir()) == ["libbridge.so", "libvehicle.so"]
    assert os.environ["VBI_FMU_LIB_DIR"] == str(libs)
    assert vbi.__version__ == "0.1.0"


def read_csv(path):
    """(header, {name: float64 array}) of a CSV, parsed by Python's float (exact for the shortest
    round-trip digits vbi writes)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header = rows[0]
    return header, {name: np.array([float(r[k]) for r in rows[1:]]) for k, name in enumerate(header)}


def cli_csv(out, command, scenario, *options):
    """The columns of `vbi COMMAND SCENARIO --out OUT OPTIONS…`, which must succeed."""
    done = cli(command, scenario, "--quiet", "--out", out, *options)
    assert done.returncode == 0, done.stderr
    return read_csv(out)[1]


def assert_same_bits(ours, theirs):
    assert list(ours) == list(theirs)
    for name in theirs:
        a, b = np.asarray(ours[name]), theirs[name]
        assert a.dtype == np.float64 and a.shape == b.shape, name
        assert np.array_equal(a.view(np.uint64), b.view(np.uint64)), f"{name}: first difference at {np.argmax(a != b)}"


def test_run_on_the_demo_equals_the_cli_csv_bit_for_bit(tmp_path):
    assert_same_bits(vbi.run(DEMO, frame=False), cli_csv(tmp_path / "demo.csv", "run", DEMO))
    # With the command line's options as keywords, and as a DataFrame (pandas is installed).
    options = ("--coupling", "implicit", "--step", "0.002", "--every", "3")
    theirs = cli_csv(tmp_path / "implicit.csv", "run", DEMO, *options)
    frame = vbi.run(DEMO, coupling="implicit", step=0.002, every=3)
    assert type(frame).__name__ == "DataFrame"
    assert_same_bits({name: frame[name].to_numpy() for name in frame.columns}, theirs)


def test_reference_equals_the_cli_csv_bit_for_bit(tmp_path):
    assert_same_bits(vbi.reference(DEMO, frame=False), cli_csv(tmp_path / "reference.csv", "reference", DEMO))


def test_modes_and_comfort_equal_the_cli_json(tmp_path):
    arch = ROOT / "scenarios" / "virm6-coach-arch2d.toml"
    done = cli("modes", arch, "--max-frequency", "30", "--json")
    assert done.returncode == 0, done.stderr
    theirs = json.loads(done.stdout)
    ours = vbi.modes(arch, max_frequency=30)
    assert ours["frequency_hz"].tolist() == theirs["frequencies_hz"]
    assert ours["kind"] == theirs["kinds"]
    out = tmp_path / "demo.csv"
    assert cli("run", DEMO, "--quiet", "--out", out).returncode == 0
    done = cli("comfort", out, "--json")
    assert done.returncode == 0, done.stderr
    theirs = json.loads(done.stdout)["vehicle.body[1].a"]
    _, columns = read_csv(out)
    ours = vbi.comfort(columns["vehicle.body[1].a"], 0.001)
    for key in ("peak", "rms", "wb_rms", "vdv", "mtvv", "en12299_p95", "eurocode_level", "iso2631_perception"):
        assert ours[key] == theirs[key], key


def test_a_bad_scenario_raises_with_the_cli_message(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(DEMO.read_text().replace("mass = 5750.0", "mass = -5750.0"))
    done = cli("run", bad, "--quiet", "--out", tmp_path / "out.csv")
    assert done.returncode == 1
    message = done.stderr.strip().removeprefix("error: ")
    assert "train.vehicle[1].mass" in message
    for call in (lambda: vbi.run(bad), lambda: vbi.check(bad), lambda: vbi.reference(bad)):
        with pytest.raises(vbi.VbiError) as raised:
            call()
        assert str(raised.value) == message
    # A run option the file's values contradict: the same message as `vbi run --step 9`.
    done = cli("run", DEMO, "--quiet", "--step", "9", "--out", tmp_path / "out.csv")
    with pytest.raises(vbi.VbiError) as raised:
        vbi.run(DEMO, step=9)
    assert str(raised.value) == done.stderr.strip().removeprefix("error: ")
    assert isinstance(raised.value, ValueError)
    assert not (tmp_path / "out.csv").exists()


def ssp_parts(ssp, folder):
    """The FMUs, the connections and the step of an SSP archive, read with the standard library."""
    with zipfile.ZipFile(ssp) as archive:
        archive.extractall(folder)
    root = ElementTree.parse(folder / "SystemStructure.ssd").getroot()
    ns = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription"}
    fmus = {c.get("name"): folder / c.get("source") for c in root.iterfind(".//ssd:Component", ns)}
    connections = [
        (f"{c.get('startElement')}.{c.get('startConnector')}", f"{c.get('endElement')}.{c.get('endConnector')}")
        for c in root.iterfind(".//ssd:Connection", ns)
    ]
    step = float(root.find(".//{http://opensimulationplatform.com/SSP/OSPAnnotations}FixedStepAlgorithm").get("baseStepSize"))
    return fmus, connections, step


def test_cosim_couples_the_fmus_of_an_ssp_as_the_cli_runs_it(tmp_path):
    # The VIRM-6 in bogies over the 25 m beam (12 contacts): the system `vbi run --ssp` writes.
    scenario = tmp_path / "virm6.toml"
    scenario.write_text(
        "[bridge]\nlength = 25.0\nEI = 8.3e9\nmass_per_length = 2303.0\n"
        "[train]\npreset = \"virm6\"\nmodel = \"2dof\"\nspeed_kmh = 125.0\n[run]\nstep = 0.001\n"
    )
    ssp = tmp_path / "system.ssp"
    done = cli("run", scenario, "--quiet", "--out", tmp_path / "direct.csv", "--ssp", ssp)
    assert done.returncode == 0, done.stderr
    for scheme in (["--order", "bridge,vehicle"], ["--coupling", "jacobi"], ["--coupling", "implicit"]):
        out = tmp_path / "cli.csv"
        done = cli("run", ssp, "--quiet", "--out", out, *scheme)
        assert done.returncode == 0, done.stderr
        header, theirs = read_csv(out)
        fmus, connections, step = ssp_parts(ssp, tmp_path / "unpacked")
        settings = {"order": ["bridge", "vehicle"]} if scheme[0] == "--order" else {"coupling": scheme[1]}
        end = theirs["time"][-1]
        ours = vbi.cosim(fmus, connections, end, step=step, variables=header[1:], frame=False, **settings)
        assert_same_bits(ours, theirs)
        assert np.max(np.abs(ours["bridge.midspan.u"])) > 1e-3, "the train bends the beam"


def test_cosim_runs_a_pythonfmu_fmu_as_fmpy_does(tmp_path):
    built = subprocess.run(
        [sys.executable, "-m", "pythonfmu", "build", "-f", str(ROOT / "tests/pythonfmu/oscillator.py"), "-d", str(tmp_path)],
        capture_output=True,
        text=True,
    )
    assert built.returncode == 0, built.stderr
    from fmpy import simulate_fmu

    fmu = tmp_path / "Oscillator.fmu"
    theirs = simulate_fmu(str(fmu), stop_time=2.0, step_size=0.01, output_interval=0.01)
    ours = vbi.cosim({"osc": fmu}, [], 2.0, step=0.01, frame=False)
    assert len(ours["time"]) == len(theirs)
    for name in ("x", "v"):
        assert np.max(np.abs(ours[f"osc.{name}"] - theirs[name])) <= 1e-12 * np.max(np.abs(theirs[name]))


def test_a_study_gives_the_cli_sweep_cases(tmp_path):
    out = tmp_path / "sweep"
    done = cli("sweep", DEMO, "--speeds", "80:120:20", "--out", out, "--quiet")
    assert done.returncode == 0, done.stderr
    theirs = sorted((json.loads(p.read_text()) for p in out.glob("case-*.json")), key=lambda c: c["index"])
    cases = vbi.Study(DEMO)._run("speed_kmh", "80:120:20", False, False)
    frame = vbi.Study(DEMO).speeds(80, 120, 20, progress=False)
    assert [c["value"] for c in cases] == [80.0, 100.0, 120.0] == frame["speed_kmh"].tolist()
    for ours, cli_case in zip(cases, theirs):
        assert ours == cli_case
    assert frame["peak"].tolist() == [c["peak"] for c in theirs]


def test_the_example_reproduces_the_demo_and_plots_it(tmp_path):
    figure = tmp_path / "demo.png"
    done = subprocess.run(
        [sys.executable, str(ROOT / "python/examples/demo.py"), str(figure)],
        capture_output=True,
        text=True,
        env={**os.environ, "MPLBACKEND": "Agg"},
    )
    assert done.returncode == 0, done.stderr
    assert figure.stat().st_size > 10_000
    assert "governs" in done.stdout and "largest difference from the reference" in done.stdout
    reported = float(done.stdout.split("largest difference from the reference ")[1].split(" m")[0])
    assert reported < 1e-6, "co-simulation and reference agree on the 25 m beam to a micrometre"


def test_ctrl_c_stops_a_run_and_raises_keyboard_interrupt(tmp_path):
    # 10⁷ steps (about half a minute): Ctrl-C after a second ends it at the next communication point.
    script = f"import vbi\nvbi.run({str(DEMO)!r}, end=10000.0)\nprint('finished')\n"
    child = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    import signal
    import time

    time.sleep(2.0)
    started = time.monotonic()
    child.send_signal(signal.SIGINT)
    out, err = child.communicate(timeout=20)
    assert time.monotonic() - started < 5.0
    assert child.returncode != 0 and "KeyboardInterrupt" in err and "finished" not in out, err


def test_python_arguments_are_checked_as_python(tmp_path):
    one = vbi.run(DEMO, variables="bridge.midspan.u", frame=False)
    assert list(one) == ["time", "bridge.midspan.u"]
    with pytest.raises(TypeError):
        vbi.comfort(None, 0.001)
    with pytest.raises(vbi.VbiError, match="end: must be a number > 0"):
        vbi.cosim({"osc": tmp_path / "missing.fmu"}, [], 0.0)
    with pytest.raises(vbi.VbiError, match="20 Hz"):
        vbi.comfort(np.zeros(100), 0.1)
