"""AtronBasicPy: the atron_basic controller written in Python, as an FMU.

The same variables as controller_fmu's atron_basic (names, types,
causality, start values), the same algorithm (gait_learner.py, a bit-exact
port of the C core), built into an FMI 2.0 Co-Simulation FMU by pythonfmu
0.7.0: `make python-fmu` writes build/python-fmus/atron_basic_py.fmu, which
sim_host, fmpy and other masters run like the C FMUs
(controller_fmu/README.md, "Learners written in Python").  A new learner
starts from a copy of this file: keep the variables, change `do_step`.
"""
from __future__ import annotations

from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Integer, Real

import gait_learner as gl

CONNECTORS = 8
N_ACTIONS = 3


class AtronBasicPy(Fmi2Slave):
    author = "gait-learning project (controller_fmu/python)"
    description = "ATRON module controller in Python: the paper's basic distributed learning strategy"
    copyright = "Copyright (c) 2026, the gait-learning project contributors"
    license = "BSD 2-Clause License (SPDX: BSD-2-Clause); full text in documentation/LICENSE.txt"
    version = "1.2"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.module_id, self.seed, self.strategy, self.connectors = 0, 1, gl.PAPER, CONNECTORS
        self.alpha, self.epsilon, self.period, self.reward_timeout, self.speed = 0.1, 0.2, 7.0, 0.2, 1.047
        self.reward, self.angle, self.reward_count = 0.0, 0.0, 0
        self.msg_in = [0] * CONNECTORS
        self.iteration, self.action, self.repeated, self.mode, self.command = 0, 0, 0, gl.POSITION, 0.0
        self.msg_out = [0] * CONNECTORS
        self.q = [0.0] * N_ACTIONS
        self._start = 0.0
        self._started = False
        par, fixed = Fmi2Causality.parameter, Fmi2Variability.fixed
        for name, desc in (("module_id", "module number; selects this module's random stream"),
                           ("seed", "seed of the trial"),
                           ("strategy", "learning strategy: 0 paper, 1 ase, 2 random"),
                           ("connectors", "connectors used for messages")):
            self.register_variable(Integer(name, causality=par, variability=fixed, description=desc))
        for name, desc in (("alpha", "EMA smoothing factor"), ("epsilon", "exploration probability"),
                           ("period", "learning iteration T, s"),
                           ("reward_timeout", "start the next iteration alone after T * (1 + this)"),
                           ("speed", "commanded rotation speed, rad/s")):
            self.register_variable(Real(name, causality=par, variability=fixed, description=desc))
        self.register_variable(Real("reward", causality=Fmi2Causality.input,
                                    description="shared reward: the latest, of iteration reward_count - 1"))
        self.register_variable(Real("angle", causality=Fmi2Causality.input,
                                    description="measured centre-joint angle, rad"))
        self.register_variable(Integer("reward_count", causality=Fmi2Causality.input,
                                       variability=Fmi2Variability.discrete,
                                       description="rewards broadcast so far; 0 = none yet"))
        self._array("msg_in", self.msg_in, Fmi2Causality.input, "message word arriving on connector [c]")
        out, disc = Fmi2Causality.output, Fmi2Variability.discrete
        for name in ("iteration", "action", "repeated", "mode"):
            self.register_variable(Integer(name, causality=out, variability=disc))
        self.register_variable(Real("command", causality=out, variability=disc,
                                    description="rad/s when mode = velocity (0), rad when position (1)"))
        self._array("msg_out", self.msg_out, out, "message word to send on connector [c]")
        for a in range(N_ACTIONS):
            self.register_variable(Real(f"q[{a + 1}]", causality=Fmi2Causality.local,
                                        getter=lambda a=a: self.q[a], description="value estimate Q[A]"))

    def _array(self, name: str, values: list, causality, description: str) -> None:
        for c in range(CONNECTORS):
            setter = (lambda v, c=c: values.__setitem__(c, int(v))) if causality == Fmi2Causality.input else None
            self.register_variable(Integer(f"{name}[{c + 1}]", causality=causality,
                                           variability=Fmi2Variability.discrete, description=description,
                                           getter=lambda c=c: values[c], setter=setter))

    def setup_experiment(self, start_time, stop_time, tolerance):
        self._start = start_time

    def exit_initialization_mode(self):
        if not (0 < self.alpha <= 1 and 0 <= self.epsilon <= 1 and self.period >= 0.01
                and self.strategy in (gl.PAPER, gl.ASE, gl.RANDOM) and 0 <= self.connectors <= CONNECTORS):
            raise ValueError("a parameter is out of range (alpha in (0, 1], epsilon in [0, 1], period >= "
                             "0.01 s, strategy 0..2, connectors 0..8)")
        self._learner = gl.Learner(self.strategy, self.alpha, self.epsilon, N_ACTIONS,
                                   self.seed & gl.M32, self.module_id & gl.M32)
        self._clock = gl.Clock(self.period, self.reward_timeout, self._start)
        self._rhythm = gl.Rhythm(self.angle)
        self._publish(self._start)

    def _publish(self, now: float) -> None:
        phase = self._clock.phase(now)
        self.mode, self.command = self._rhythm.command(self._learner.action, self.angle, phase, self.speed)
        self.iteration = self._clock.iteration
        self.action = self._learner.action
        self.repeated = self._learner.repeated
        self.q[:] = self._learner.q
        word = self._clock.message()
        for c in range(CONNECTORS):
            self.msg_out[c] = word if c < self.connectors else 0

    def do_step(self, current_time, step_size):
        b = self._clock.tick(current_time, current_time + step_size, self.reward_count,
                             self.msg_in[:self.connectors])
        if b == gl.BOUNDARY_REWARD:
            self._learner.reward(self.reward)
        if b != gl.BOUNDARY_NONE:
            self._rhythm.begin()
        self._publish(current_time + step_size)
        return True
