"""A third-party FMU for the interop test, made with PythonFMU: a damped oscillator x'' = -w^2 x - 2 z w x'
+ f, advanced by the exact free response plus a held force, in Python."""
import math

from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Real


class Oscillator(Fmi2Slave):
    author = "vbi tests"
    description = "damped oscillator (PythonFMU)"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.omega = 6.0
        self.zeta = 0.05
        self.force = 0.0
        self.x = 1.0
        self.v = 0.0
        self.register_variable(Real("omega", causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed))
        self.register_variable(Real("zeta", causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed))
        self.register_variable(Real("force", causality=Fmi2Causality.input))
        self.register_variable(Real("x", causality=Fmi2Causality.output))
        self.register_variable(Real("v", causality=Fmi2Causality.output))

    def do_step(self, current_time, step_size):
        w, z, h = self.omega, self.zeta, step_size
        xs = self.force / (w * w)
        wd = w * math.sqrt(1 - z * z)
        e = math.exp(-z * w * h)
        x0, v0 = self.x - xs, self.v
        c, s = math.cos(wd * h), math.sin(wd * h)
        self.x = xs + e * (x0 * c + (v0 + z * w * x0) / wd * s)
        self.v = e * (v0 * c - (w * w * x0 + z * w * v0) / wd * s)
        return True
