"""The setpoint-driven arms (:class:`~fuzzyarm.plants.base.Plant`) the teleoperation loop drives.

An arm is reset to joint angles q0 [rad] with the loop period [s] (``period``, which the loop
updates when its rate changes), receives joint setpoints with ``command(q)``, and
``advance(dt)`` simulates dt seconds, returning the measured joint angles [rad]. ``tip()`` is
the true tip position [in, base frame] when the arm knows more than its joint angles (flexible
booms), else None. ``warm_up()`` runs the arm's compiled kernels once (before a real-time
session starts, so that nothing compiles inside its timed loop) and leaves the arm to be reset.

- :class:`KinematicArm`: executes every setpoint ideally (the simulator's mode 2, SPEC §5.4);
- :class:`JointServoArm`: SM²'s joints 1–3 as the friction study's joint plant, each under
  its tuned servo (the servo path without the arm's coupling);
- :class:`MujocoTeleopArm`: the 7-DOF SM² in MuJoCo (:mod:`fuzzyarm.plants.mujoco_arm`)
  with lumped boom flexibility, LuGre joint friction and the gravity-compensation residual;
  its joint servos run at their own rate with a friction-study controller on joints 1–3
  (the report's structure: fuzzy friction compensation in the servo path, tuned gains from
  :mod:`fuzzyarm.plants.gains`) and follow the loop's setpoints interpolated linearly over
  one loop period.
"""

from __future__ import annotations

import math

import numpy as np

from fuzzyarm.infra.checks import number, one_of
from fuzzyarm.infra.errors import InputError
from fuzzyarm.infra.optional import available
from fuzzyarm.kinematics import Robot
from fuzzyarm.plants.base import SetpointRamp


def have_mujoco() -> bool:
    """True when the optional MuJoCo dependency (``fuzzyarm[sim]``) is importable."""
    return available("mujoco")


SERVOS = ("pd", "pid", "fuzzy-e")
"""Servo controllers of the MuJoCo arm's joints 1–3 (tuned gains of the friction study)."""


class KinematicArm:
    """Executes setpoints ideally: the measured angles after any advance are the command."""

    def __init__(self, n: int) -> None:
        self.n, self.period = int(n), 0.025
        self._q = np.zeros(self.n)

    def reset(self, q0: np.ndarray, period: float) -> np.ndarray:
        self._q, self.period = np.array(q0, dtype=float), float(period)
        return self._q.copy()

    def command(self, q: np.ndarray) -> None:
        self._q = np.array(q, dtype=float)

    def advance(self, dt: float) -> np.ndarray:
        return self._q.copy()

    def tip(self) -> None:
        return None

    def warm_up(self) -> None:
        """Nothing to compile."""


class JointServoArm:
    """SM²'s joints 1–3 as the joint plant (:class:`~fuzzyarm.plants.joint.JointPlant`: the
    flexible drive, friction, delay and encoder of each joint, no coupling), each under its
    servo, following setpoints interpolated over one period as :class:`MujocoTeleopArm` does.

    ``servo``: the tuned controller of the joints (``SERVOS``, gains from the tuning file
    ``tuned``, default the shipped one); ``plant``: the joint plant (default
    ``JointPlant()``; its control rate is the servo rate). Measured angles: the encoders of the
    last servo cycle (at :meth:`reset`: the quantised start angles). Along the same reference
    it runs exactly as :func:`~fuzzyarm.plants.joint.simulate_joint`.
    """

    def __init__(self, plant=None, servo: str = "fuzzy-e", tuned=None) -> None:
        from fuzzyarm.friction.controllers import JointController
        from fuzzyarm.plants.gains import tuned_configs
        from fuzzyarm.plants.joint import JointPlant

        one_of(servo, "servo", SERVOS)
        self.plant = JointPlant() if plant is None else plant
        configs = tuned_configs(servo, tuned=tuned)
        if self.plant.n != len(configs):
            raise InputError(f"joint plant: {self.plant.n} joints, the servos drive "
                             f"{len(configs)}")
        self.n, self.servo_name = self.plant.n, servo
        self.period, self.time = 1.0, 0.0
        self._dt = 1.0 / self.plant.control_rate
        self._controllers = [JointController(c) for c in configs]
        self._servos: list = []
        self._ramp = SetpointRamp(np.zeros(self.n))
        self._q_meas = np.zeros(self.n)

    def reset(self, q0: np.ndarray, period: float) -> np.ndarray:
        from fuzzyarm.plants.joint import JointServo

        number(period, "period", "joint plant", above=0.0, unit="s")
        q0 = np.asarray(q0, dtype=float)
        self._servos = [JointServo(self.plant, j, ctl, q0[j])
                        for j, ctl in enumerate(self._controllers)]
        self.period, self.time = float(period), 0.0
        self._ramp = SetpointRamp(q0)
        q_res = 2 * np.pi / self.plant.encoder_counts
        self._q_meas = np.array([np.round(s.state[self.plant.sensed_index] / q_res) * q_res
                                 for s in self._servos])
        return self._q_meas.copy()

    def command(self, q: np.ndarray) -> None:
        self._ramp.command(self.time, np.asarray(q, dtype=float), self.period)

    def advance(self, dt: float) -> np.ndarray:
        end = self.time + dt
        k0 = self._servos[0].cycles
        count = 0
        while (k0 + count) * self._dt < end - 1e-9 * self._dt:
            count += 1
        if count:
            refs = [self._ramp.at((k0 + i) * self._dt, self.period) for i in range(count)]
            q_ref = np.array([r[0] for r in refs])
            v_ref = np.array([r[1] for r in refs])
            zeros = np.zeros(count)
            for j, servo in enumerate(self._servos):
                log = servo.run(np.ascontiguousarray(q_ref[:, j]),
                                np.ascontiguousarray(v_ref[:, j]), zeros)
                self._q_meas[j] = log[-1, 2]
        self.time = end
        if not np.all(np.isfinite(self._q_meas)):
            raise InputError("joint plant: simulation diverged (NaN)")
        return self._q_meas.copy()

    def tip(self) -> None:
        return None

    def warm_up(self) -> None:
        """One servo cycle from rest at zero (compiles or loads the closed-loop kernel); the
        arm is then left to be reset."""
        self.reset(np.zeros(self.n), self._dt)
        self.command(np.zeros(self.n))
        self.advance(self._dt)


class MujocoTeleopArm:
    """The SM² in MuJoCo, driven by setpoints of the ``sm2`` (7 joints) or ``sm2-planar3``
    (joints 2–4; joints 1, 5, 6, 7 held at ``fixed``) robot.

    ``servo``: controller of joints 1–3 (``SERVOS``, gains from the friction study's tuning
    file ``tuned``; joints 4–7 have the arm's friction-free 3-Hz PD servo); ``servo_rate``
    [Hz]; ``flexible``: the booms' lumped mid-link springs; ``physics_rate`` [Hz] (None: the
    smallest multiple of the servo rate ≥ 2 kHz); ``plant``: a
    :class:`~fuzzyarm.plants.joint.JointPlant` for the drives and friction (its control rate
    is replaced by ``servo_rate``).
    """

    def __init__(self, robot: Robot, servo: str = "fuzzy-e", servo_rate: float = 500.0,
                 flexible: bool = True, physics_rate: float | None = None, tuned=None,
                 plant=None, fixed=(0.0, 0.0, 0.0, 0.0)) -> None:
        from fuzzyarm.friction.controllers import JointController
        from fuzzyarm.plants.gains import tuned_configs
        from fuzzyarm.plants.joint import JointPlant
        from fuzzyarm.plants.mujoco_arm import ArmConfig, MujocoArm

        if robot.name not in ("sm2", "sm2-planar3") or robot.n not in (7, 3):
            raise InputError(f"the MuJoCo arm is the SM²: use robot sm2 or sm2-planar3, not "
                             f"{robot.name!r}")
        one_of(servo, "servo", SERVOS)
        servo_rate = number(servo_rate, "servo_rate", "MuJoCo arm", at_least=40.0,
                            at_most=20000.0, unit="Hz")
        if physics_rate is None:
            physics_rate = servo_rate * math.ceil(2000.0 / servo_rate)
        plant = (JointPlant() if plant is None else plant).with_(control_rate=float(servo_rate))
        self.robot, self.n, self.servo_name = robot, robot.n, servo
        self.time = 0.0
        self._joints = np.arange(7) if robot.n == 7 else np.array([1, 2, 3])
        self._fixed = np.asarray(fixed, dtype=float)
        if self._fixed.shape != (4,) or not np.all(np.isfinite(self._fixed)):
            raise InputError("fixed: need the angles of joints 1, 5, 6, 7 [rad]")
        self._config = ArmConfig(joint=plant, driven=7, flexible=bool(flexible),
                                 physics_rate=float(physics_rate))
        self._controllers = [JointController(c) for c in tuned_configs(servo, tuned=tuned)]
        self._mujoco = MujocoArm(self._config, q_start=self._embed(robot.q_home))
        self._servo = None
        self.period = 1.0
        """Setpoint interpolation time [s] (the loop period)."""
        self._ramp = SetpointRamp(np.zeros(7))

    def _embed(self, q: np.ndarray) -> np.ndarray:
        """The 7 SM² joint angles of robot joint angles q."""
        out = np.empty(7)
        out[[0, 4, 5, 6]] = self._fixed
        out[self._joints] = q
        return out

    def reset(self, q0: np.ndarray, period: float) -> np.ndarray:
        from fuzzyarm.plants.mujoco_arm import ArmServo

        number(period, "period", "MuJoCo arm", above=0.0, unit="s")
        q7 = self._embed(np.asarray(q0, dtype=float))
        self._servo = ArmServo(self._mujoco, self._controllers, q7)
        self.period, self.time = float(period), 0.0
        self._ramp = SetpointRamp(q7)
        return self._measured()

    def command(self, q: np.ndarray) -> None:
        self._ramp.command(self.time, self._embed(np.asarray(q, dtype=float)), self.period)

    def advance(self, dt: float) -> np.ndarray:
        servo = self._servo
        end = self.time + dt
        zeros = np.zeros(7)
        while servo.time < end - 1e-9 * servo.dt:
            q_ref, v_ref = self._ramp.at(servo.time, self.period)
            servo.cycle(q_ref, v_ref, zeros)
        self.time = end
        q = self._measured()
        if not np.all(np.isfinite(q)):
            raise InputError("MuJoCo arm: simulation diverged (NaN)")
        return q

    def _measured(self) -> np.ndarray:
        """Measured robot joint angles: encoders on joints 1–3, true angles of joints 4–7."""
        servo = self._servo
        q7 = np.concatenate([servo.q_meas, servo.q[3:]])
        return q7[self._joints]

    def tip(self) -> np.ndarray:
        from fuzzyarm.plants.mujoco_arm import INCH

        return self._servo.tip / INCH

    def warm_up(self) -> None:
        """One servo cycle at the home pose: compiles (or loads) the servo's control law and
        the friction kernel. The arm is then left to be reset."""
        from fuzzyarm.plants.mujoco_arm import ArmServo

        q7 = self._embed(np.asarray(self.robot.q_home, dtype=float))
        servo = ArmServo(self._mujoco, self._controllers, q7)
        servo.cycle(q7, np.zeros(7), np.zeros(7))

    @property
    def deflection(self) -> np.ndarray:
        """Mid-boom spring angles [rad] of links 2 and 3 (zeros for rigid booms)."""
        data, model = self._mujoco.data, self._mujoco.model
        if not self._config.flexible:
            return np.zeros(2)
        return np.array([data.qpos[model.joint(f"flex{i}").qposadr[0]] for i in (2, 3)])
