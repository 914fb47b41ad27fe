"""The first real-time session on an empty numba cache holds its rate: the warm-up before the
clock starts compiles (or loads) every kernel the session uses — IK, kinematics, safety, the
input source's and the arm's — so nothing compiles inside the timed loop (issue 23, item 1).

Wall-clock checks in a subprocess with a fresh ``NUMBA_CACHE_DIR``: marked ``realtime``."""

import json
import os
import subprocess
import sys

import pytest

from fuzzyarm.plants.arms import have_mujoco

SESSIONS = [
    ("sm2", 40, "kinematic"),
    ("sm2-planar3", 30, "kinematic"),
    pytest.param("sm2", 40, "mujoco",
                 marks=pytest.mark.skipif(not have_mujoco(), reason="needs fuzzyarm[sim]")),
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
