"""Input sources: the bird emulator's statistics, recorded streams, the planar projection."""

import math

import numpy as np
import pytest

from fuzzyarm.infra.errors import InputError, ParseError
from fuzzyarm.kinematics import preset
from fuzzyarm.teleop import (
    BirdConfig,
    BirdEmulator,
    InputMap,
    QueueSource,
    ReplaySource,
    TaskMap,
    load_stream,
)
from fuzzyarm.teleop.inputs import bird_config


def bird(robot="sm2", seed=3, **changes):
    r = preset(robot)
    tm = TaskMap(r)
    home = tm.pose(r.fk(r.q_home))
    return BirdEmulator(tm, BirdConfig(**changes), InputMap(offset=tuple(home)), seed=seed)


def poll(source, t_end, rate=1000.0):
    """Every distinct sample seen when polling at ``rate`` Hz."""
    seen = {}
    for now in np.arange(0.0, t_end, 1.0 / rate):
        s = source.latest(now)
        if s is not None:
            assert s.t <= now + 1e-12
            seen[s.seq] = s
    return [seen[k] for k in sorted(seen)]


def test_bird_rate_latency_drops_and_determinism():
    b = bird()
    samples = poll(b, 60.0)
    t = np.array([s.t for s in samples])
    seq = np.array([s.seq for s in samples])
    assert 0.97 * 20 * 60 < len(samples) <= 20 * 60  # ≤ 20 Hz, about 1 % lost
    assert np.all(np.diff(t) > 0)
    dt = np.diff(t)[np.diff(seq) == 1]
    assert np.mean(dt) == pytest.approx(0.05, abs=5e-4)
    assert 0.003 < np.std(dt) < 0.008  # the 4-ms jitter of both ends
    lost = 1 - len(samples) / (seq[-1] + 1)
    assert 0.002 < lost < 0.03
    # each sample appears about 30 ms after its nominal time
    assert np.mean(t - seq * 0.05) == pytest.approx(0.030, abs=1e-3)
    again = poll(bird(), 60.0, rate=333.0)
    same = {s.seq: s for s in again}
    for s in samples[::50]:
        np.testing.assert_array_equal(same[s.seq].pose, s.pose)


def test_bird_noise_and_quantisation():
    b = bird(speed=1e-9, spread=0.0)  # the operator holds still at the start pose
    poses = np.array([s.pose for s in poll(b, 120.0, rate=200.0)])
    assert np.std(poses[:, :3], axis=0) == pytest.approx([0.02] * 3, rel=0.1)
    assert np.std(poses[:, 3:], axis=0) == pytest.approx([math.radians(0.1)] * 2, rel=0.1)
    lsb = 36.0 / 2**15
    np.testing.assert_allclose(poses[:, :3] / lsb, np.round(poses[:, :3] / lsb), atol=1e-9)
    noisy = bird_config("noisy")
    assert (noisy.position_noise, noisy.angle_noise) == (0.1, pytest.approx(math.radians(0.5)))


def test_bird_saturates_at_the_device_range():
    # robot-frame x = 150 in is 77 in ahead of the device origin at the home tip (72.7 in)
    b = bird(waypoints=((0.0, 0, 0, 0, 0, 0), (1.0, 150.0, 0, 0, 0, 0)), position_noise=0.0)
    assert b.latest(5.0).pose[0] == pytest.approx(36.0 - 36.0 / 2**15)  # the largest word
    assert b.latest(0.2).pose[0] == pytest.approx(-36.0)  # robot x = 0: 72.7 in behind


def test_random_waypoints_are_reachable_with_beta_zero():
    b = bird("sm2", seed=11)
    robot = b.task_map.robot
    for tau in np.linspace(0.0, 120.0, 97):
        pose = b.true_pose(tau)
        assert not b.task_map.clamp(b.task_map.task(pose))[1]
    for q in b._waypoints:
        assert abs(robot.fk(q)[4]) < 1e-12  # β = θ1 + θ5 = 0 at every waypoint


def test_scripted_waypoints_are_followed_smoothly():
    points = ((0.0, 50.0, 0.0, 20.0, 0.0, 0.0), (2.0, 60.0, 5.0, 10.0, 0.1, -0.2))
    b = bird(waypoints=points)
    np.testing.assert_allclose(b.true_pose(-1.0), points[0][1:])
    np.testing.assert_allclose(b.true_pose(1.0), np.mean([points[0][1:], points[1][1:]], 0))
    np.testing.assert_allclose(b.true_pose(9.0), points[1][1:])
    with pytest.raises(InputError, match="waypoints"):
        BirdConfig(waypoints=((1.0, 0, 0, 0, 0, 0), (0.5, 0, 0, 0, 0, 0)))


@pytest.mark.parametrize("field,value", [("rate", 0.0), ("latency", -0.1),
                                         ("drop_probability", 1.0), ("bits", 1)])
def test_bad_bird_settings_are_refused(field, value):
    with pytest.raises(InputError, match=field):
        BirdConfig(**{field: value})


def test_planar_projection_radial_and_signed():
    robot = preset("sm2-planar3")
    radial = TaskMap(robot)
    np.testing.assert_allclose(radial.task(np.array([30.0, 40.0, 7.0, 1.0, 2.0])), [50.0, 7.0])
    signed = TaskMap(robot, projection="signed", azimuth=math.pi / 2)
    np.testing.assert_allclose(signed.task(np.array([30.0, 40.0, 7.0, 0, 0])), [40.0, 7.0])
    np.testing.assert_allclose(signed.task(np.array([0.0, -40.0, 7.0, 0, 0])), [-40.0, 7.0])
    np.testing.assert_allclose(radial.task(radial.pose([55.0, -3.0])), [55.0, -3.0])
    assert radial.outer == pytest.approx(38.23 + 38.23 + 16.548)


def test_sm2_pose_task_and_reach():
    robot = preset("sm2")
    tm = TaskMap(robot)
    np.testing.assert_allclose(tm.task(np.array([1.0, 2.0, 3.0, 4.0, 5.0])),
                               [1, 2, 3, 4, 0, 5])
    assert 93.0 < tm.outer <= robot.reach  # the numeric maximum reach of the DH chain
    x, clamped = tm.clamp(np.array([300.0, 0, 0, 0, 0, 0]))
    assert clamped and np.linalg.norm(x[:3]) == pytest.approx(tm.outer)


def write(tmp_path, text, name="s.csv"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_replay_plays_at_its_timestamps_with_gaps(tmp_path):
    path = write(tmp_path, "t,x,y,z,alpha,gamma\n0,1,2,3,0,0\n0.05,1,2,3,0,0\n2.0,4,5,6,0.1,0\n")
    src = ReplaySource.from_file(path)
    assert src.latest(-0.01) is None
    assert src.latest(0.07).seq == 1
    assert src.latest(1.99).seq == 1  # the gap: the newest sample just gets older
    np.testing.assert_allclose(src.latest(2.0).pose, [4, 5, 6, 0.1, 0])
    assert src.end == 2.0


@pytest.mark.parametrize("text,where,what", [
    ("x,y\n1,2\n", ":1:1:", "lacks column 't'"),
    ("t,x,y,z,alpha,gamma\n0,1,2,3,4\n", ":2:1:", "expected 6 fields"),
    ("t,x,y,z,alpha,gamma\n0,1,two,3,4,5\n", ":2:5:", "'y': 'two' is not a number"),
    ("t,x,y,z,alpha,gamma\n0,1,2,3,4,5\n0,1,2,3,4,5\n", ":3:1:", "later than"),
    ("t,x,y,z,alpha,gamma\nnan,1,2,3,4,5\n", ":2:1:", "finite"),
    ("t,x,y,z,alpha,gamma\n", ":1:1:", "no samples"),
    ("", ":1:1:", "empty stream"),
])
def test_malformed_streams_name_the_line(tmp_path, text, where, what):
    with pytest.raises(ParseError, match=what) as info:
        load_stream(write(tmp_path, text))
    assert where in str(info.value)


def test_nan_values_load_and_the_loop_rejects_them_later(tmp_path):
    t, poses = load_stream(write(tmp_path, "gamma,alpha,z,y,x,t,extra\n0,0,3,2,1,0.5,zz\n"
                                           "nan,0,3,2,1,0.6,zz\n"))
    np.testing.assert_allclose(t, [0.5, 0.6])
    np.testing.assert_allclose(poses[0], [1, 2, 3, 0, 0])
    assert np.isnan(poses[1, 4])


def test_unreadable_streams_are_clear_errors(tmp_path):
    with pytest.raises(InputError, match="no such stream"):
        load_stream(tmp_path / "missing.csv")
    with pytest.raises(InputError, match="folder"):
        load_stream(tmp_path)
    binary = tmp_path / "b.csv"
    binary.write_bytes(b"\xff\xfe\x00garbage")
    with pytest.raises(ParseError, match="UTF-8"):
        load_stream(binary)


def test_queue_source_keeps_the_newest():
    import queue

    q = queue.Queue()
    src = QueueSource(q)
    q.put((0.1, [1.0, 2, 3, 0, 0]))
    q.put((0.3, [4.0, 2, 3, 0, 0]))
    q.put((0.2, [9.0, 2, 3, 0, 0]))  # out of order: dropped
    s = src.latest(0.5)
    assert s.t == 0.3 and s.pose[0] == 4.0
    q.put([7.0, 0, 0, 0, 0])
    assert src.latest(0.6).t == 0.6
