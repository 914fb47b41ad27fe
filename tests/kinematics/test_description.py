"""Robot description files: YAML/JSON (planar, DH) and URDF."""

import json
import math
import sys

import numpy as np
import pytest

from fuzzyarm.infra.errors import DefinitionError, InputError, ParseError
from fuzzyarm.kinematics import load_robot, preset


def test_yaml_planar_description(tmp_path):
    path = tmp_path / "arm.yaml"
    path.write_text("name: two\ntype: planar\nlengths: [40, 40]\nq_home: [-2.0, 2.2]\n")
    robot = load_robot(path)
    q = np.array([-2.0, 2.2])
    assert robot.name == "two" and robot.planar
    np.testing.assert_allclose(robot.fk(q), preset("planar2").fk(q))
    np.testing.assert_allclose(robot.q_home, q)


def test_json_dh_description_with_limits(tmp_path):
    path = tmp_path / "arm.json"
    doc = {"type": "dh", "convention": "standard",
           "dh": [{"a": 40.0}, {"a": 40.0, "theta_offset": 0.0}],
           "q_min": [-3, -3], "q_max": [3, 3]}
    path.write_text(json.dumps(doc))
    robot = load_robot(path)
    assert robot.name == "arm" and robot.m == 3
    np.testing.assert_allclose(robot.fk(np.array([0.3, 0.4]))[:2],
                               preset("planar2").fk(np.array([0.3, 0.4])))
    np.testing.assert_array_equal(robot.q_max, [3, 3])


def test_description_errors_name_the_file_and_key(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("type: planar\nlengths: [1, 2]\nlenghts: [3]\n")
    with pytest.raises(DefinitionError, match=r"bad\.yaml.*lenghts"):
        load_robot(bad)
    broken = tmp_path / "broken.json"
    broken.write_text('{"type": "planar",\n "lengths": [1, 2,]}')
    with pytest.raises(ParseError) as info:
        load_robot(broken)
    assert info.value.line == 2
    with pytest.raises(InputError, match="not found"):
        load_robot(tmp_path / "missing.yaml")



@pytest.mark.parametrize(("text", "words"), [
    ("type: planar\nlengths: 5\n", ["'lengths'", "list of numbers"]),
    ("type: planar\nlengths: [30, a]\n", ["'lengths'", "list of numbers"]),
    ("type: planar\nlengths: [30, 20]\nl_max: abc\n", ["'l_max'", "a number"]),
    ("type: planar\nlengths: [30, 20]\nname: [1, 2]\n", ["'name'", "a string"]),
    ("type: planar\nlengths: [30, 20]\nq_home: [1]\n", ["q_home", "2 joint values"]),
    ("type: planar\nlengths: [30, 20]\nq_min: [.nan, 0]\n", ["q_min", "NaN"]),
    ("type: planar\n", ["missing key 'lengths'"]),
    ("type: dh\ndh: 5\n", ["'dh'", "list of rows"]),
    ("type: dh\ndh: [[0, 0, 40]]\n", ["DH row 1", "4 finite numbers"]),
    ("type: dh\ndh: [[0, 0, 40, 0]]\nlinear: [[1, 2], [1]]\n", ["linear rows"]),
])
def test_malformed_values_name_the_file_and_key(tmp_path, text, words):
    path = tmp_path / "arm.yaml"
    path.write_text(text)
    with pytest.raises(DefinitionError) as info:
        load_robot(path)
    for word in ["arm.yaml", *words]:
        assert word in str(info.value)

URDF = """<?xml version="1.0"?>
<robot name="two_link">
  <link name="base"/><link name="upper"/><link name="fore"/><link name="tool"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="upper"/>
    <origin xyz="0 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="1" velocity="1"/>
  </joint>
  <joint name="elbow" type="continuous">
    <parent link="upper"/><child link="fore"/>
    <origin xyz="40 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/>
  </joint>
  <joint name="flange" type="fixed">
    <parent link="fore"/><child link="tool"/><origin xyz="40 0 0" rpy="0 0 0"/>
  </joint>
</robot>
"""


def test_urdf_chain_matches_planar2(tmp_path):
    pytest.importorskip("yourdfpy")
    path = tmp_path / "two.urdf"
    path.write_text(URDF)
    robot = load_robot(path)
    assert robot.name == "two_link" and robot.n == 2
    np.testing.assert_array_equal(robot.q_min, [-3, -math.inf])
    q = np.array([-2.0, 2.2])
    np.testing.assert_allclose(robot.fk(q)[:2], preset("planar2").fk(q), atol=1e-9)
    np.testing.assert_allclose(robot.fk_jacobian(q)[1][:2], preset("planar2").jacobian(q),
                               atol=1e-9)


def test_urdf_without_yourdfpy_says_how_to_install(tmp_path, monkeypatch):
    path = tmp_path / "two.urdf"
    path.write_text(URDF)
    monkeypatch.setitem(sys.modules, "yourdfpy", None)  # import now raises ImportError
    with pytest.raises(InputError, match=r"fuzzyarm\[urdf\]"):
        load_robot(path)


def test_urdf_with_prismatic_joint_is_refused(tmp_path):
    pytest.importorskip("yourdfpy")
    path = tmp_path / "slide.urdf"
    path.write_text(URDF.replace('type="continuous"', 'type="prismatic"').replace(
        '<axis xyz="0 0 1"/>\n  </joint>\n  <joint name="flange"',
        '<axis xyz="0 0 1"/><limit lower="0" upper="1" effort="1" velocity="1"/>\n  </joint>\n'
        '  <joint name="flange"'))
    with pytest.raises(DefinitionError, match=r"elbow.*prismatic"):
        load_robot(path)


def test_yaml_dh_with_linear_rows_reproduces_sm2(tmp_path):
    sm2 = preset("sm2")
    rows = "\n".join(f"  - [{', '.join(repr(float(v)) for v in row)}]" for row in sm2.dh)
    lin = "\n".join(f"  - [{', '.join(repr(float(v)) for v in row)}]" for row in sm2.linear)
    path = tmp_path / "sm2.yml"
    path.write_text(f"name: my-sm2\ntype: dh\nconvention: standard\ndh:\n{rows}\n"
                    f"linear:\n{lin}\nl_max: 38.23\n")
    robot = load_robot(path)
    q = np.array([0.2, 0.5, -1.1, 0.4, 0.1, -0.3, 0.6])
    np.testing.assert_allclose(robot.fk(q), sm2.fk(q), atol=1e-12)
    np.testing.assert_allclose(robot.jacobian(q), sm2.jacobian(q), atol=1e-12)
    assert robot.m == 6 and robot.l_max == 38.23
