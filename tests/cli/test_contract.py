"""The CLI contract: every malformed argument or file gives a non-zero exit status, exactly one
line on stderr and no traceback, for every sub-command (new ones must join ``CASES``)."""

from __future__ import annotations

import contextlib
import io

import pytest

from fuzzyarm.cli import _command_modules, main
from fuzzyarm.infra import shipped

BIG = "9" * 5000
UNWRITABLE = "{file}/out"  # below a regular file: no one can create it, root included

# (command words, arguments); placeholders: {missing} {folder} {binary} {latin1} {empty}
# {file} (a text file) {csv} (a good flc eval batch) and the robot files {latin1_yaml} {ctrl}
# {deep} {digits} {deep_json} {digits_json}
CASES = [
    ("flc eval", "{missing}.fcl --input e=0"),
    ("flc eval", "{folder}/c.fcl --input e=0"),
    ("flc eval", "{binary} --input e=0"),
    ("flc eval", "{latin1} --input e=0"),
    ("flc eval", "{empty} --input e=0"),
    ("flc eval", "{missing}.txt --input e=0"),
    ("flc eval", "joint1_error_only --input e=nan"),
    ("flc eval", "joint1_error_only --input e=inf"),
    ("flc eval", "joint1_error_only --input e=abc"),
    ("flc eval", f"joint1_error_only --input e={BIG}"),
    ("flc eval", "joint1_error_only --input x=1"),
    ("flc eval", "joint1_error_only --input"),
    ("flc eval", "joint1_error_only --csv {folder}"),
    ("flc eval", "joint1_error_only --csv {latin1}"),
    ("flc eval", "joint1_error_only --csv {binary}"),
    ("flc eval", "joint1_error_only --csv {csv} --out {folder}"),
    ("flc eval", "joint1_error_only --csv {csv} --out " + UNWRITABLE),
    ("flc compile", "joint1_error_only --resolution abc"),
    ("flc compile", "joint1_error_only --resolution 99999999999999999999"),
    ("flc compile", "joint1_error_only --resolution -1"),
    ("flc compile", "joint1_error_only --resolution 1e3"),
    ("flc compile", "{folder}/x.fis"),
    ("flc convert", "joint1_error_only {folder}"),
    ("flc convert", "joint1_error_only " + UNWRITABLE + ".fis"),
    ("flc convert", "joint1_error_only {folder}/b.txt"),
    ("flc convert", "{binary} {folder}/b.fis"),
    ("flc plot", "joint1_error_only -o {folder}"),
    ("flc plot", "joint1_error_only -o " + UNWRITABLE + ".png"),
    ("flc plot", "joint1_error_only -o {folder}/x.txt"),
    ("flc plot", "joint1_error_only --output nosuch -o {folder}/x.png"),
    ("flc examples", "--copy {file}"),
    ("flc examples", "--copy " + UNWRITABLE),
    ("flc export", "joint1_error_only --target c98 --out {folder}/x"),
    ("flc export", "joint1_error_only --target c99"),
    ("flc export", "joint1_error_only --target c99 --out {file}"),
    ("flc export", "joint1_error_only --target c99 --out " + UNWRITABLE),
    ("flc export", "joint1_error_only --target c99 --out {folder}/x --name 9lives"),
    ("flc export", "joint1_error_only --target c99 --out {folder}/x --name int"),
    ("flc export", "joint1_error_only --target c99 --out {folder}/x --bits 16"),
    ("flc export", "joint1_error_only --target c99-fixed --out {folder}/x --bits 12"),
    ("flc export", "joint1_error_only --target c99-fixed --out {folder}/x --bits 8"),
    ("flc export", "joint1_error_only --target c99 --out {folder}/x --resolution 1"),
    ("flc export", "joint1_error_only --target c99 --out {folder}/x --verify -3"),
    ("flc export", "{binary} --target c99 --out {folder}/x"),
    ("flc export", "{missing} --target c99 --out {folder}/x"),
    ("friction run", "--controller pd --payload 1e308"),
    ("friction run", "--controller pd --payload nan"),
    ("friction run", "--controller pd --payload -1"),
    ("friction run", "--controller pd --friction-scale inf"),
    ("friction run", "--controller pd --friction-scale -2"),
    ("friction run", "--controller pd --hold nan"),
    ("friction run", "--controller pd --tuned {folder}"),
    ("friction run", "--controller pd --tuned {missing}.json"),
    ("friction run", "--controller pd --tuned {latin1}"),
    ("friction run", "--controller pd --tuned {binary}"),
    ("friction run", "--controller pd --plot {folder}"),
    ("friction run", "--controller nosuch"),
    ("friction export", "--controller nosuch --out {folder}/x"),
    ("friction export", "--controller fuzzy-e --joint 4 --out {folder}/x"),
    ("friction export", "--controller fuzzy-e --out {file}"),
    ("friction export", "--controller fuzzy-e --out " + UNWRITABLE),
    ("friction export", "--controller fuzzy-e --out {folder}/x --name 2x"),
    ("friction export", "--controller fuzzy-e --out {folder}/x --verify -1"),
    ("friction export", "--controller fuzzy-e --out {folder}/x --tuned {missing}.json"),
    ("friction export", "--controller fuzzy-e --out {folder}/x --tuned {binary}"),
    ("friction study", "--out {file}"),
    ("friction study", "--out " + UNWRITABLE),
    ("friction study", "--hold nan --out {folder}/s"),
    ("friction study", "--jobs x"),
    ("friction study map", "--out {file}"),
    ("friction study map", "--param nosuch=1,2 --out {folder}/m"),
    ("friction study map", "--budget -3 --out {folder}/m"),
    ("ik simulate", "--target 1e308,1e308"),
    ("ik simulate", "--target nan,0"),
    ("ik simulate", "--target inf,0"),
    ("ik simulate", "--target 1,"),
    ("ik simulate", "--q0 a,b"),
    ("ik simulate", f"--q0 {BIG},0"),
    ("ik simulate", "--rate 0"),
    ("ik simulate", "--rate nan"),
    ("ik simulate", "--rate 1e308"),
    ("ik simulate", "--t-end inf"),
    ("ik simulate", "--steps -1"),
    ("ik simulate", "--steps 99999999999999999999"),
    ("ik simulate", "--robot {missing}.yaml"),
    ("ik simulate", "--robot {folder}"),
    ("ik simulate", "--robot {latin1_yaml}"),
    ("ik simulate", "--robot {ctrl}"),
    ("ik simulate", "--robot {deep}"),
    ("ik simulate", "--robot {digits}"),
    ("ik simulate", "--robot {deep_json}"),
    ("ik simulate", "--robot {digits_json}"),
    ("ik simulate", "--save {folder}"),
    ("ik simulate", "--save " + UNWRITABLE + ".csv"),
    ("ik simulate", "--plot {folder}/x.png.d --target 1,1"),
    ("ik simulate", "--load {missing}.csv"),
    ("ik simulate", "--load {binary}"),
    ("ik simulate", "--params {missing}.json"),
    ("ik simulate", "--params {latin1}"),
    ("ik simulate", "--option nosuch=1"),
    ("ik simulate", "--robot panda --target 0.4,0.2,0.3 --quat 0,0,0,0"),
    ("ik simulate", "--robot panda --target 0.4,0.2,0.3 --rpy 1,2"),
    ("ik simulate", "--robot panda --tip nosuch"),
    ("ik fk", "--robot panda --q 0,0,0"),
    ("ik fk", "--robot panda --q 0,nan,0,0,0,0,0"),
    ("ik fk", "--robot {missing}.yaml --q 0"),
    ("ik fk", "--robot {latin1_yaml} --q 0"),
    ("ik fk", "--robot panda"),
    ("ik bench", "--robot sm2"),
    ("ik bench", "--robot panda --poses 0"),
    ("ik bench", "--robot panda --method nosuch"),
    ("ik bench", "--robot panda --method dls:nosuch=1"),
    ("ik bench", "--robot panda --tol nan"),
    ("ik bench", "--robot panda --iterations 0"),
    ("ik study", "nosuch"),
    ("ik study", "fikm --out {file}"),
    ("ik study", "fikm --params {missing}.json --out {folder}/s"),
    ("ik study", "fikm --budget -5 --out {folder}/s"),
    ("reproduce", "--out {file}"),
    ("reproduce", "--out " + UNWRITABLE),
    ("reproduce", "--only nosuch --out {folder}/r"),
    ("sweep fikm", "--trajectories -1 --out {folder}/s"),
    ("sweep fikm", "--rate nan --out {folder}/s"),
    ("sweep fikm", "--out {file}"),
    ("sweep fikm", "--robot {missing}.yaml --out {folder}/s"),
    ("sweep fikm", "--method nosuch --out {folder}/s"),
    ("sweep friction", "--param nosuch=1:2:3 --out {folder}/s"),
    ("sweep friction", "--param friction_scale=1:x:3 --out {folder}/s"),
    ("sweep friction", "--budget 0 --out {folder}/s"),
    ("sweep friction", "--out {file}"),
    ("teleop", "--rate 0 --headless --duration 1 --no-realtime"),
    ("teleop", "--rate nan --headless --duration 1 --no-realtime"),
    ("teleop", "--duration nan --headless --no-realtime"),
    ("teleop", "--input replay {missing}.csv --headless --no-realtime"),
    ("teleop", "--input replay {folder} --headless --no-realtime"),
    ("teleop", "--input replay {latin1} --headless --no-realtime"),
    ("teleop", "--input replay {binary} --headless --no-realtime"),
    ("teleop", "--input replay {empty} --headless --no-realtime"),
    ("teleop", "--scale nan --headless --duration 1 --no-realtime"),
    ("teleop", "--q0 x --headless --duration 1 --no-realtime"),
    ("teleop", "--log {folder} --headless --duration 1 --no-realtime"),
    ("teleop", "--log " + UNWRITABLE + ".csv --headless --duration 1 --no-realtime"),
    ("teleop", "--watchdog -1 --headless --duration 1 --no-realtime"),
    ("teleop", "--max-joint-speed inf --headless --duration 1 --no-realtime"),
    ("ui", "--port -5"),
    ("ui", "--port 70000"),
    ("ui", "--port abc"),
    ("ui", "--workdir {missing}"),
    ("ui", "--workdir {file}"),
    ("ui", "--host nosuch.invalid --port 0"),
    ("teleop plot", "{missing}.csv"),
    ("teleop plot", "{folder}"),
    ("teleop plot", "{latin1}"),
    ("teleop plot", "{binary}"),
    ("teleop plot", "{empty}"),
    ("teleop study", "--out {file}"),
    ("teleop study", "--params {missing}.json --out {folder}/t"),
]


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    root = tmp_path_factory.mktemp("contract")
    folder = root / "folder"
    folder.mkdir()
    paths = {
        "missing": root / "missing",
        "folder": folder,
        "file": root / "file.txt",
        "binary": root / "binary.csv",
        "latin1": root / "latin1.csv",
        "latin1_yaml": root / "latin1.yaml",
        "empty": root / "empty.csv",
        "csv": root / "batch.csv",
        "single": root / "single.fcl",
        "ctrl": root / "ctrl.yaml",
        "deep": root / "deep.yaml",
        "digits": root / "digits.yaml",
        "deep_json": root / "deep.json",
        "digits_json": root / "digits.json",
    }
    paths["file"].write_text("text\n")
    paths["binary"].write_bytes(bytes(range(256)) * 4)
    paths["latin1"].write_bytes("t,x,y,z,alpha,gamma\n0,é,0,0,0,0\n".encode("latin-1"))
    paths["latin1_yaml"].write_bytes("type: planar\nlengths: [1, 1]  # é\n".encode("latin-1"))
    paths["empty"].write_text("")
    paths["csv"].write_text("e\n0.001\n")
    fcl = shipped.controller("joint1_error_only").read_text()
    paths["single"].write_text(fcl.replace("TERM ZE :=", "TERM ZE := 0.0; TERM ZZ :=", 1))
    paths["ctrl"].write_text("type: planar\x07\nlengths: [1, 1]\n")
    paths["deep"].write_text("type: planar\nlengths: " + "[" * 5000 + "]" * 5000 + "\n")
    paths["digits"].write_text(f"type: planar\nlengths: [{BIG}, 1]\n")
    paths["deep_json"].write_text('{"type": "planar", "lengths": ' + "[" * 5000 + "]" * 5000 + "}")
    paths["digits_json"].write_text(f'{{"type": "planar", "lengths": [{BIG}, 1]}}')
    return {k: str(v) for k, v in paths.items()}


def _argv(command: str, args: str, files: dict[str, str]) -> list[str]:
    return command.split() + [part.format(**files) for part in args.split()]


def test_a_singleton_input_term_converts_to_fis_as_a_zero_width_triangle(files, tmp_path):
    """MATLAB reads ``trimf [a a a]`` (1 at a, 0 elsewhere), so FCL's singleton input term has
    an exact FIS form: the conversion succeeds and the FIS file evaluates as the FCL one."""
    from fuzzyarm.fuzzy import load

    target = tmp_path / "single.fis"
    code, err = _run(["flc", "convert", str(files["single"]), str(target)])
    assert code == 0, err
    assert "'ZE':'trimf',[0 0 0]" in target.read_text()
    original, converted = load(files["single"]), load(target)
    for e in (-0.004, -0.0001, 0.0, 0.0001, 0.003):
        assert converted.evaluate({"e": e}) == pytest.approx(original.evaluate({"e": e}))


def _run(argv: list[str]) -> tuple[int, str]:
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        try:
            code = main(argv)
        except SystemExit as exc:  # argparse
            code = exc.code
    return code, err.getvalue()


@pytest.mark.parametrize(("command", "args"), CASES, ids=[f"{c}|{a[:40]}" for c, a in CASES])
def test_malformed_input_is_one_line_without_traceback(command, args, files):
    code, err = _run(_argv(command, args, files))
    assert code not in (0, None), f"exit status {code}; stderr: {err!r}"
    assert "Traceback" not in err
    lines = err.strip("\n").split("\n")
    assert len(lines) == 1 and lines[0].startswith("fuzzyarm"), err


def test_every_sub_command_is_in_the_table():
    commands = {" ".join(m.COMMAND) for m in _command_modules()}
    assert commands == {c for c, _ in CASES}
