"""The Vehicle and Bridge FMUs in fmpy: validation, simulation, physics, FMU state, threads, bad input."""
import shutil
import subprocess
import threading
from pathlib import Path

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave, fmi2CallbackFunctions, fmi2CallbackLoggerTYPE
from fmpy.validation import validate_fmu

H = 2.0**-10  # a communication step that makes t = k·H exact in binary


def peak_frequency(signal, dt, band):
    """Frequency of the largest spectral peak in `band` (Hann window, 16x zero padding, parabolic
    interpolation of the log magnitude): accurate to a small fraction of 1/T."""
    x = (signal - np.mean(signal)) * np.hanning(len(signal))
    n = 16 * len(x)
    spectrum = np.abs(np.fft.rfft(x, n))
    f = np.fft.rfftfreq(n, dt)
    inside = np.where((f >= band[0]) & (f <= band[1]))[0]
    k = inside[np.argmax(spectrum[inside])]
    a, b, c = np.log(spectrum[k - 1 : k + 2])
    return f[k] + 0.5 * (a - c) / (a - 2 * b + c) * (f[1] - f[0])


class Calls:
    """An fmi_call_logger that keeps every call's line."""

    def __init__(self):
        self.lines = []

    def __call__(self, line):
        self.lines.append(line)

    def statuses(self):
        """The statuses returned (fmi2Instantiate returns a pointer, fmi2FreeInstance nothing)."""
        known = {"OK", "Warning", "Discard", "Error", "Fatal", "Pending"}
        returned = {line.rsplit("-> ", 1)[1].strip() for line in self.lines if "-> " in line}
        assert not any(line.startswith("fmi2Instantiate") and line.endswith("-> 0x0") for line in self.lines)
        return returned & known


def test_both_fmus_validate(fmus):
    for case in fmus.values():
        for name in ("Vehicle", "Bridge"):
            assert validate_fmu(case[name]) == [], f"{case[name]}"


def test_simulate_with_input_signals_every_call_ok(fmus):
    t = np.linspace(0.0, 1.0, 11)
    force = np.array(list(zip(t, np.full_like(t, 12.5), 1e5 * t)), dtype=[("time", float), ("contact[1].x", float), ("contact[1].force", float)])
    calls = Calls()
    result = simulate_fmu(fmus["single"]["Bridge"], stop_time=1.0, step_size=H, output_interval=H, input=force, fmi_call_logger=calls)
    assert calls.statuses() == {"OK"}, calls.statuses()
    assert sum("fmi2DoStep" in line for line in calls.lines) == 1024
    assert result["midspan.u"][-1] < 0.0

    rail = np.array(list(zip(t, 0.002 * np.sin(2 * np.pi * t), 0.004 * np.pi * np.cos(2 * np.pi * t))), dtype=[("time", float), ("contact[1].u", float), ("contact[1].v", float)])
    calls = Calls()
    result = simulate_fmu(fmus["single"]["Vehicle"], stop_time=1.0, step_size=H, output_interval=H, input=rail, fmi_call_logger=calls)
    assert calls.statuses() == {"OK"}, calls.statuses()
    assert np.max(np.abs(result["body[1].u"])) > 0.0


def test_a_vehicle_on_its_rail_alone_in_fmpy(fmus):
    """The Vehicle FMU of a scenario with a harmonic rail (20 m, 2 mm, at 27.78 m/s) and 1 km of
    run-in, simulated by fmpy alone from its DefaultExperiment's start (before t = 0, on the approach
    track; no bridge inputs): in the steady state the sprung mass (10 % of critical) moves by its
    transmissibility times the rail's amplitude, to 1e-4."""
    md = read_model_description(fmus["rough"]["Vehicle"])
    assert float(md.defaultExperiment.startTime) == pytest.approx(-1000.0 / 27.78, abs=2e-3)
    names = {v.name for v in md.modelVariables}
    assert {"track.seed", "track.scale", "track.span"} <= names
    result = simulate_fmu(fmus["rough"]["Vehicle"], stop_time=0.0, step_size=1e-3, output_interval=1e-3, output=["body[1].u"])
    t, u = result["time"], result["body[1].u"]
    m, k, c = 5750.0, 1.595e6, 19152.0
    w = 2 * np.pi * 27.78 / 20.0
    expected = 0.002 * np.sqrt((k * k + (c * w) ** 2) / ((k - m * w * w) ** 2 + (c * w) ** 2))
    steady = u[(t > -12.0) & (t < -1.0)]
    assert abs(np.max(np.abs(steady)) / expected - 1.0) < 1e-4, (np.max(np.abs(steady)), expected)


def test_input_derivatives_make_a_ramp_exact(fmus):
    """The rail under a sprung mass rises as a ramp r = s t. Given as values at the communication points
    only, the FMU holds them over each step (error O(h)); given with fmi2SetRealInputDerivatives, the
    step is exact: u = s (t − sin(ωt)/ω) for the undamped mass (ω² = k/m), to rounding."""
    md = read_model_description(fmus["single"]["Vehicle"])
    vr = {v.name: v.valueReference for v in md.modelVariables}
    slope, h, steps = 0.01, 0.01, 100
    omega = np.sqrt(1.595e6 / 5750.0)

    def run(with_derivatives):
        s = FMU2Slave(guid=md.guid, unzipDirectory=extract(fmus["single"]["Vehicle"]), modelIdentifier="Vehicle", instanceName="ramp")
        s.instantiate()
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        s.exitInitializationMode()
        u = []
        for k in range(steps):
            t = k * h
            s.setReal([vr["contact[1].u"], vr["contact[1].v"]], [slope * t, slope])
            if with_derivatives:
                s.setRealInputDerivatives([vr["contact[1].u"]], [1], [slope])
            s.doStep(t, h)
            u.append(s.getReal([vr["body[1].u"]])[0])
        s.terminate()
        s.freeInstance()
        return np.array(u)

    t = h * np.arange(1, steps + 1)
    exact = slope * (t - np.sin(omega * t) / omega)
    assert np.max(np.abs(run(True) - exact)) < 1e-12 * slope
    assert np.max(np.abs(run(False) - exact)) > 1e-5 * slope


def test_bridge_settles_at_the_static_deflection(fmus):
    """5 % modal damping, a constant 100 kN held at midspan (speed 0: a contact without a position
    signal otherwise moves on at the train speed): after 6 s the midspan deflection is P L³/48EI
    (to 0.1 %: the 10-mode truncation is 2.5e-4, the remaining transient 1.2e-4)."""
    p, length, ei = 1.0e5, 25.0, 2.87e9 * 2.8869925658333333
    result = simulate_fmu(fmus["damped"]["Bridge"], stop_time=6.0, step_size=H, output_interval=H, start_values={"speed": 0.0, "contact[1].x": 12.5, "contact[1].force": p})
    expected = -p * length**3 / (48 * ei)
    assert abs(result["midspan.u"][-1] / expected - 1) < 1e-3


def test_bridge_rings_at_its_first_frequency(fmus):
    """Undamped, a force applied suddenly at midspan: the free vibration about the static position has
    the first natural frequency, 4.77 Hz (App. G.1, eq. G.2; (π/L)² √(EI/m) / 2π = 4.767 Hz)."""
    result = simulate_fmu(fmus["single"]["Bridge"], stop_time=40.0, step_size=H, output_interval=H, start_values={"speed": 0.0, "contact[1].x": 12.5, "contact[1].force": 1e5})
    f = peak_frequency(result["midspan.u"], H, (2.0, 10.0))
    exact = (np.pi / 25.0) ** 2 * np.sqrt(2.87e9 * 2.8869925658333333 / 2303.0) / (2 * np.pi)
    assert abs(f - 4.77) < 0.01 and abs(f - exact) < 2e-3, f


def undamped(fmu, model):
    """Start values that switch off every damper of the VIRM-6 vehicle model."""
    md = read_model_description(fmu)
    return {v.name: 0.0 for v in md.modelVariables if v.name.endswith("damping") and v.causality == "parameter"}


def ring(fmu, model, start_values=None, stop=200.0, dt=1.0 / 64):
    """The vehicle on rigid track after a 10 mm step in rail height under every contact."""
    values = undamped(fmu, model)
    values.update({f"contact[{i}].u": 0.01 for i in range(1, 13)})
    values.update(start_values or {})
    return simulate_fmu(fmu, stop_time=stop, step_size=dt, output_interval=dt, start_values=values)


def test_one_dof_vehicle_frequencies(fmus):
    """C.39–C.40: 0.95 Hz under a motor coach (bogie 1), 1.04 Hz under a trailer coach (bogie 3)."""
    dt = 1.0 / 64
    r = ring(fmus["1dof"]["Vehicle"], "1dof", dt=dt)
    for bogie, expected in [(1, 0.95), (3, 1.04)]:
        f = peak_frequency(r[f"body[{bogie}].u"], dt, (0.5, 2.0))
        assert abs(f - expected) < 0.01, (bogie, f)


def test_two_dof_vehicle_frequencies(fmus):
    """C.27–C.38: bogie 2 (motor coach, motor bogie) 0.87/4.19 Hz, bogie 1 (motor coach, trailer bogie)
    0.84/4.72 Hz, bogie 3 (trailer coach, trailer bogie) 0.91/4.72 Hz, to 0.01 Hz."""
    dt = 1.0 / 64
    r = ring(fmus["2dof"]["Vehicle"], "2dof", dt=dt)
    for bogie, (low, high) in [(2, (0.87, 4.19)), (1, (0.84, 4.72)), (3, (0.91, 4.72))]:
        f_low = peak_frequency(r[f"body[{bogie}].u"], dt, (0.5, 2.0))
        f_high = peak_frequency(r[f"body[{bogie}].a"], dt, (3.0, 6.0))
        assert abs(f_low - low) < 0.01 and abs(f_high - high) < 0.01, (bogie, f_low, f_high)


def coach_frequencies(coach_mass, inertia, lh, bogies):
    """Undamped frequencies of the 4-DOF coach (C.3.3) from its mass and stiffness matrices, written
    here from Table C.3 independently of the FMU: dofs bounce, pitch, front frame, rear frame."""
    ks = [b["ks"] for b in bogies]
    kp = [b["kp"] for b in bogies]
    xi = [lh, -lh]
    k = np.zeros((4, 4))
    for j in range(2):
        d = np.zeros(4)
        d[0], d[1], d[2 + j] = 1.0, xi[j], -1.0
        k += ks[j] * np.outer(d, d)
        k[2 + j, 2 + j] += kp[j]
    m = np.diag([coach_mass, inertia, bogies[0]["mf"], bogies[1]["mf"]])
    w2 = np.linalg.eigvals(np.linalg.solve(m, k))
    return np.sort(np.sqrt(np.real(w2))) / (2 * np.pi)


def test_coach_bounce_and_pitch_frequencies(fmus, capsys):
    """The full coach (C.3.3): a step under the front bogie only excites bounce and pitch; their
    frequencies match the eigenvalues of the coach's matrices to 0.01 Hz, and are printed."""
    dt = 1.0 / 64
    fmu = fmus["coach"]["Vehicle"]
    values = {f"contact[{i}].u": 0.0 for i in range(1, 13)}
    values["contact[1].u"] = 0.01
    r = ring(fmu, "coach", start_values=values, dt=dt)
    bounce = peak_frequency(r["coach[1].u"], dt, (0.5, 2.0))
    pitch = peak_frequency(r["coach[1].pitch"], dt, (0.5, 2.0))
    trailer = {"mf": 4970.0, "kp": 3.4e6, "ks": 920000.0}
    motor = {"mf": 8620.0, "kp": 5.0e6, "ks": 920000.0}
    expected = coach_frequencies(51500.0, 3091341.0, 10.0, [trailer, motor])
    with capsys.disabled():
        print(f"\ncoach 1 (motor coach): bounce {bounce:.3f} Hz, pitch {pitch:.3f} Hz; eigenfrequencies {np.round(expected, 3)} Hz")
    assert min(abs(bounce - e) for e in expected[:2]) < 0.01
    assert min(abs(pitch - e) for e in expected[:2]) < 0.01
    assert abs(bounce - pitch) > 0.05


def run_with_state(fmu, inputs, start_values, split=2.0, stop=4.0):
    """An uninterrupted run, and a run serialized at `split` and restarted from the bytes in a new
    instance (fmpy's fmu_state)."""
    whole = simulate_fmu(fmu, stop_time=stop, step_size=H, output_interval=H, input=inputs, start_values=start_values)
    md = read_model_description(fmu)
    unzipdir = extract(fmu)
    slave = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier=md.coSimulation.modelIdentifier, instanceName="first")
    slave.instantiate()
    simulate_fmu(unzipdir, stop_time=split, step_size=H, output_interval=H, input=inputs, start_values=start_values, fmu_instance=slave, terminate=False, model_description=md)
    state = slave.getFMUState()
    data = slave.serializeFMUState(state)
    slave.freeFMUState(state)
    slave.freeInstance()
    rest = simulate_fmu(fmu, start_time=split, stop_time=stop, step_size=H, output_interval=H, input=inputs, fmu_state=bytes(data))
    shutil.rmtree(unzipdir, ignore_errors=True)
    return whole, rest


def test_serialized_state_restarts_bit_for_bit(fmus):
    t = np.linspace(0.0, 5.0, 501)  # beyond the stop time: fmpy has no derivative at the last point
    rail = np.array(list(zip(t, 0.002 * np.sin(3 * t), 0.006 * np.cos(3 * t), -0.018 * np.sin(3 * t))), dtype=[("time", float), ("contact[1].u", float), ("contact[1].v", float), ("contact[1].a", float)])
    loads = np.array(list(zip(t, 27.78 * t - 2.0, 5e4 * (1 + np.sin(5 * t)))), dtype=[("time", float), ("contact[1].x", float), ("contact[1].force", float)])
    for fmu, inputs, names in [
        (fmus["2dof"]["Vehicle"], rail, ["body[1].u", "body[1].a", "contact[1].force"]),
        (fmus["single"]["Bridge"], loads, ["midspan.u", "contact[1].u", "contact[1].a"]),
    ]:
        whole, rest = run_with_state(fmu, inputs, {})
        after = whole["time"] >= 2.0
        assert np.array_equal(whole["time"][after], rest["time"])
        for name in names:
            assert np.array_equal(whole[name][after], rest[name]), name


def test_two_instances_on_two_threads_equal_sequential_runs(fmus):
    fmu = fmus["single"]["Bridge"]
    cases = [{"speed": 0.0, "contact[1].x": 8.0, "contact[1].force": 1e5}, {"speed": 0.0, "contact[1].x": 17.0, "contact[1].force": 6e4}]
    sequential = [simulate_fmu(fmu, stop_time=2.0, step_size=H, output_interval=H, start_values=c)["midspan.u"] for c in cases]
    parallel = [None, None]

    def run(k):
        parallel[k] = simulate_fmu(fmu, stop_time=2.0, step_size=H, output_interval=H, start_values=cases[k])["midspan.u"]

    threads = [threading.Thread(target=run, args=(k,)) for k in range(2)]
    for th in threads:
        th.start()
    for th in threads:
        th.join()
    for s, p in zip(sequential, parallel):
        assert np.array_equal(s, p)


def test_every_binary_exports_the_34_functions(fmus, tmp_path):
    names = """GetTypesPlatform GetVersion SetDebugLogging Instantiate FreeInstance SetupExperiment
    EnterInitializationMode ExitInitializationMode Terminate Reset GetReal GetInteger GetBoolean GetString
    SetReal SetInteger SetBoolean SetString GetFMUstate SetFMUstate FreeFMUstate SerializedFMUstateSize
    SerializeFMUstate DeSerializeFMUstate GetDirectionalDerivative SetRealInputDerivatives
    GetRealOutputDerivatives DoStep CancelStep GetStatus GetRealStatus GetIntegerStatus GetBooleanStatus
    GetStringStatus""".split()
    assert len(names) == 34
    for name in ("Vehicle", "Bridge"):
        folder = extract(fmus["single"][name], str(tmp_path / name))
        out = subprocess.run(["nm", "-D", "--defined-only", str(Path(folder) / "binaries" / "linux64" / f"{name}.so")], capture_output=True, text=True, check=True).stdout
        exported = {line.split()[-1] for line in out.splitlines() if line.split()[-1].startswith("fmi2")}
        assert exported == {"fmi2" + n for n in names}, exported ^ {"fmi2" + n for n in names}


class Log:
    """Callbacks whose logger keeps every message."""

    def __init__(self):
        self.messages = []
        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = fmi2CallbackLoggerTYPE(self._log)
        # The FMUs declare canNotUseMemoryManagementFunctions: the other callbacks stay NULL.

    def _log(self, env, name, status, category, message):
        self.messages.append((status, message.decode()))

    def text(self):
        return "\n".join(m for _, m in self.messages)


def slave(fmu, log, guid=None, unzipdir=None):
    md = read_model_description(fmu)
    unzipdir = unzipdir or extract(fmu)
    s = FMU2Slave(guid=guid or md.guid, unzipDirectory=unzipdir, modelIdentifier=md.coSimulation.modelIdentifier, instanceName="bad")
    s.instantiate(callbacks=log.callbacks, loggingOn=False)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    return s, vr


def test_nan_input_is_refused_naming_the_variable(fmus):
    log = Log()
    s, vr = slave(fmus["single"]["Bridge"], log)
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.exitInitializationMode()
    with pytest.raises(FMICallException):
        s.setReal([vr["contact[1].force"]], [float("nan")])
    assert "contact[1].force" in log.text() and "finite" in log.text()
    s.freeInstance()


def test_step_before_initialization_is_an_illegal_call_sequence(fmus):
    log = Log()
    s, _ = slave(fmus["single"]["Vehicle"], log)
    with pytest.raises(FMICallException):
        s.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.001)
    assert "illegal call sequence" in log.text()
    s.freeInstance()


def test_negative_mass_is_refused_at_exit_initialization(fmus):
    log = Log()
    s, vr = slave(fmus["single"]["Vehicle"], log)
    s.setupExperiment(startTime=0.0)
    s.enterInitializationMode()
    s.setReal([vr["vehicle[1].mass"]], [-5750.0])
    with pytest.raises(FMICallException):
        s.exitInitializationMode()
    assert "vehicle[1].mass" in log.text()
    s.freeInstance()


def test_wrong_guid_gives_null_with_a_message(fmus):
    log = Log()
    with pytest.raises(Exception, match="Failed to instantiate"):
        slave(fmus["single"]["Bridge"], log, guid="{00000000-0000-0000-0000-000000000000}")
    assert "GUID mismatch" in log.text()


def test_missing_resource_folder_gives_null_with_a_message(fmus):
    log = Log()
    unzipdir = extract(fmus["single"]["Vehicle"])
    shutil.rmtree(Path(unzipdir) / "resources")
    with pytest.raises(Exception, match="Failed to instantiate"):
        slave(fmus["single"]["Vehicle"], log, unzipdir=unzipdir)
    assert "resource folder" in log.text() and "does not exist" in log.text()


def test_the_ssp_of_vbi_run_runs_in_fmpy_and_agrees(tmp_path):
    """`vbi run --ssp` writes the system (both FMUs, the connections); fmpy's simulate_ssp (Jacobi,
    inputs held, the same 1 ms step) gives the peak midspan deflection of `vbi run` with Jacobi of
    degree 0 within 1 %."""
    from fmpy.ssp.simulation import simulate_ssp
    from conftest import ROOT, vbi_command

    scenario = tmp_path / "jacobi.toml"
    text = (ROOT / "scenarios" / "thesis-e1-single-25m.toml").read_text().replace("step = 0.001", 'step = 0.001\ncoupling = "jacobi"\nextrapolation = 0')
    scenario.write_text(text)
    csv, ssp = tmp_path / "ours.csv", tmp_path / "system.ssp"
    subprocess.run(vbi_command() + ["run", str(scenario), "--out", str(csv), "--ssp", str(ssp), "--quiet"], check=True, cwd=ROOT)
    theirs = simulate_ssp(str(ssp), stop_time=1.8, step_size=0.001)
    ours = np.genfromtxt(csv, delimiter=",", names=True)
    peak_ours = np.max(np.abs(ours["bridgemidspanu"]))
    peak_theirs = np.max(np.abs(theirs["bridge.midspan.u"]))
    assert abs(peak_theirs / peak_ours - 1) < 0.01, (peak_theirs, peak_ours)


def test_directional_derivatives_agree_with_finite_differences(fmus):
    """fmi2GetDirectionalDerivative of both FMUs (providesDirectionalDerivative="true") against
    central differences of fmi2GetReal: the bridge's accelerations in the wheel loads and all rail
    outputs in the positions, the vehicle's wheel loads and body accelerations in the rail inputs.
    The state is that of a loaded, moving bridge and a shaken train."""
    for case in ("coach", "1dof"):
        for name, knowns, unknowns in (
            ("Bridge", ["contact[1].force", "contact[2].force", "contact[1].x"], ["contact[1].a", "contact[2].a", "contact[1].u", "contact[1].v", "midspan.a"]),
            ("Vehicle", ["contact[1].u", "contact[1].v", "contact[1].a", "contact[2].a"], ["contact[1].force", "contact[2].force", "body[1].a"]),
        ):
            md = read_model_description(fmus[case][name])
            assert md.coSimulation.providesDirectionalDerivative
            vr = {v.name: v.valueReference for v in md.modelVariables}
            s = FMU2Slave(guid=md.guid, unzipDirectory=extract(fmus[case][name]), modelIdentifier=name, instanceName="dd")
            s.instantiate()
            s.setupExperiment(startTime=0.0)
            s.enterInitializationMode()
            s.exitInitializationMode()
            if name == "Bridge":
                s.setReal([vr["contact[1].x"], vr["contact[2].x"], vr["contact[1].force"], vr["contact[2].force"]], [8.0, 15.0, 1.2e5, 0.9e5])
            else:
                s.setReal([vr["contact[1].u"], vr["contact[1].v"], vr["contact[1].a"]], [-0.004, 0.02, 0.3])
            for k in range(200):
                s.doStep(k * H, H)
            known, unknown = [vr[n] for n in knowns], [vr[n] for n in unknowns]
            base = s.getReal(known)
            for j, kv in enumerate(known):
                seed = [1.0 if i == j else 0.0 for i in range(len(known))]
                dd = np.array(s.getDirectionalDerivative(unknown, known, seed))
                step = 1e-4 * max(1.0, abs(base[j]))
                s.setReal([kv], [base[j] + step])
                high = np.array(s.getReal(unknown))
                s.setReal([kv], [base[j] - step])
                low = np.array(s.getReal(unknown))
                s.setReal([kv], [base[j]])
                fd = (high - low) / (2 * step)
                scale = max(np.max(np.abs(fd)), 1e-12)
                assert np.max(np.abs(dd - fd)) <= 1e-6 * scale, (case, name, knowns[j], dd, fd)
            s.terminate()
            s.freeInstance()
