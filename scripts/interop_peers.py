"""The verification report's peers (issue 12, item 5), one JSON request on the command line, one JSON
answer on standard output:

  {"tool": "simulate_fmu", "fmu": PATH, "stop": S, "step": H, "start": {NAME: VALUE},
   "inputs": {NAME: VALUE}, "outputs": [NAME, ...]}
      fmpy's simulate_fmu, the inputs held from t = 0: {"outputs": {NAME: [value after each step]}}
  {"tool": "simulate_ssp", "ssp": PATH, "stop": S, "step": H, "watch": NAME}
      fmpy's simulate_ssp: {"peak": max |NAME|}
  {"tool": "ecos", "ssp": PATH, "stop": S, "step": H, "watch": NAME}
      ecos (ecospy), every step: {"peak": max |NAME|} (NAME as `component::variable`)

A missing tool answers {"skipped": WHY} and exits 0.
"""
import contextlib
import json
import sys


def simulate_fmu(r):
    import numpy as np
    from fmpy import simulate_fmu as run

    names = list(r["inputs"])
    signal = np.array(
        [tuple([t] + [r["inputs"][n] for n in names]) for t in (0.0, r["stop"])],
        dtype=[("time", np.float64)] + [(n, np.float64) for n in names],
    )
    result = run(
        r["fmu"],
        stop_time=r["stop"],
        step_size=r["step"],
        output_interval=r["step"],
        start_values=r["start"],
        input=signal,
        output=r["outputs"],
    )
    return {"outputs": {n: [float(v) for v in result[n][1:]] for n in r["outputs"]}}


def simulate_ssp(r):
    import numpy as np
    from fmpy.ssp.simulation import simulate_ssp as run

    result = run(r["ssp"], stop_time=r["stop"], step_size=r["step"])
    return {"peak": float(np.max(np.abs(result[r["watch"]])))}


def ecos(r):
    from ecospy import EcosSimulation

    sim = EcosSimulation(ssp_path=r["ssp"], step_size=r["step"])
    sim.init()
    peak, t, k = 0.0, 0.0, 0
    while t < r["stop"] - 1e-12:
        k += 1
        t = min(r["stop"], k * r["step"])
        sim.step_until(t)
        peak = max(peak, abs(sim.get_real(r["watch"])))
    sim.terminate()
    sim.free()
    return {"peak": peak}


if __name__ == "__main__":
    request = json.loads(sys.argv[1])
    tools = {"simulate_fmu": simulate_fmu, "simulate_ssp": simulate_ssp, "ecos": ecos}
    # The tools' own messages (fmpy warns of inputs left unset) go to standard error.
    with contextlib.redirect_stdout(sys.stderr):
        try:
            answer = tools[request["tool"]](request)
        except ImportError as e:
            answer = {"skipped": f"not installed: {e}"}
    print(json.dumps(answer))
