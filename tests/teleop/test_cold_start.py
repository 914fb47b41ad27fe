"""The first real-time session holds its rate: the warm-up before the clock starts compiles
(or loads) every numba kernel the session uses — IK, kinematics, safety, the input source's
and the arm's — so nothing compiles or loads inside the timed loop (issue 23, item 1).

Each session runs in a fresh process, whose numba dispatchers start empty (a kernel taken
from the disk cache is loaded at its first call, as a compiled one is): that no dispatcher
gains an overload while the loop runs is checked on the simulated clock (any machine, any
load), and the wall-clock consequence, no missed deadline on an empty ``NUMBA_CACHE_DIR``,
in the ``realtime`` group."""

import json
import os
import subprocess
import sys

import pytest

from fuzzyarm.plants.arms import have_mujoco

#: a session in this process; prints the overloads the dispatchers of fuzzyarm gained after
#: the clock started (nothing may be compiled or loaded then) and the session's summary
SESSION = """
import json, sys
from numba.core.dispatcher import Dispatcher
from fuzzyarm.teleop import SessionConfig, SimulatedClock, build_loop

def overloads():
    return {f"{name}.{attr}": len(obj.overloads) for name, mod in list(sys.modules.items())
            if name.startswith("fuzzyarm") for attr, obj in vars(mod).items()
            if isinstance(obj, Dispatcher)}

class Watching(SimulatedClock):
    def start(self):
        self.before = overloads()
        super().start()

robot, arm, method = sys.argv[1:4]
clock = Watching()
config = SessionConfig(robot=robot, arm=arm, method=method,
                       scheme=3 if method == "fikm" else None, rate=40.0)
summary = build_loop(config, clock=clock).run(2.0).summary()
new = {k: n - clock.before.get(k, 0) for k, n in overloads().items()
       if n > clock.before.get(k, 0)}
print(json.dumps({"new": new, "summary": summary}))
"""

NEEDS_MUJOCO = pytest.mark.skipif(not have_mujoco(), reason="needs fuzzyarm[sim]")


@pytest.mark.parametrize(("robot", "arm", "method"), [
    ("sm2", "kinematic", "fikm"),
    ("planar2", "kinematic", "fikm"),
    ("planar3", "kinematic", "dls"),
    pytest.param("sm2-planar3", "mujoco", "fikm", marks=NEEDS_MUJOCO),
])
def test_nothing_compiles_or_loads_inside_the_loop(robot, arm, method):
    done = subprocess.run([sys.executable, "-c", SESSION, robot, arm, method],
                          capture_output=True, text=True, timeout=1200)
    assert done.returncode == 0, done.stderr
    out = json.loads(done.stdout)
    assert out["new"] == {}, f"compiled or loaded inside the timed loop: {out['new']}"
    assert out["summary"]["cycles"] == 80 and out["summary"]["samples_received"] > 0


SESSIONS = [
    ("sm2", 40, "kinematic"),
    ("sm2-planar3", 30, "kinematic"),
    pytest.param("sm2", 40, "mujoco", marks=NEEDS_MUJOCO),
]


@pytest.mark.realtime
@pytest.mark.parametrize(("robot", "rate", "arm"), SESSIONS)
def test_a_first_session_on_an_empty_numba_cache_misses_no_deadline(tmp_path, robot, rate, arm):
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "numba")}
    command = [sys.executable, "-m", "fuzzyarm", "teleop", "--robot", robot, "--headless",
               "--input", "bird", "--arm", arm, "--rate", str(rate), "--duration", "3", "--json"]
    done = subprocess.run(command, env=env, capture_output=True, text=True, timeout=1200)
    assert done.returncode == 0, done.stderr
    summary = json.loads(done.stdout)
    assert summary["realtime"] and summary["samples_received"] > 0
    assert summary["missed_deadlines"] == 0, summary
    assert summary["cycles"] == 3 * rate
