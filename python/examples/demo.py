"""The demo from Python: the thesis's 25 m beam by co-simulation and by the reference solution,
compared, then the VIRM-6 full coach model over the 2D Kuilenburgse spoorbrug with its comfort per
body point; plotted with matplotlib into demo.png (or the file given).

    python python/examples/demo.py [out.png]
"""
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import vbi  # noqa: E402

SCENARIOS = pathlib.Path(__file__).resolve().parents[2] / "scenarios"


def main(out):
    beam = SCENARIOS / "demo.toml"
    cosim = vbi.run(beam, frame=False)
    ref = vbi.reference(beam, frame=False)
    difference = np.max(np.abs(cosim["bridge.midspan.u"] - ref["bridge.midspan.u"]))
    print(f"25 m beam: peak midspan deflection {np.max(np.abs(cosim['bridge.midspan.u'])):.6e} m, "
          f"largest difference from the reference {difference:.3e} m")

    virm6 = vbi.run(SCENARIOS / "virm6-coach-arch2d.toml", frame=False)
    dt = virm6["time"][1] - virm6["time"][0]
    bodies = [name for name in virm6 if name.startswith("vehicle.body[") and name.endswith(".a")]
    rated = {name: vbi.comfort(virm6[name], dt) for name in bodies}
    worst = max(rated, key=lambda name: rated[name]["peak"])
    for name in bodies:
        a = rated[name]
        mark = "  <- governs" if name == worst else ""
        print(f"{name:20} peak {a['peak']:.3f} m/s²  Wb RMS {a['wb_rms']:.3f} m/s²  {a['eurocode_level']}{mark}")

    figure, (top, bottom) = plt.subplots(2, 1, figsize=(8, 6), constrained_layout=True)
    top.plot(cosim["time"], 1e3 * cosim["bridge.midspan.u"], label="co-simulation")
    top.plot(ref["time"], 1e3 * ref["bridge.midspan.u"], "--", label="reference")
    top.set(xlabel="t [s]", ylabel="midspan deflection [mm]", title="thesis App. E.1.3: 25 m beam, 100 km/h")
    top.legend()
    bottom.plot(virm6["time"], virm6[worst], lw=0.8)
    bottom.set(xlabel="t [s]", ylabel="a [m/s²]", title=f"VIRM-6 over the 2D arch at 125 km/h: {worst}")
    figure.savefig(out, dpi=100)
    print(f"wrote {out}")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "demo.png")
