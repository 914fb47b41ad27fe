"""The `fuzzyarm` command dispatcher and shared CLI helpers."""

from __future__ import annotations

import subprocess
import sys

import pytest

from fuzzyarm.cli import _join_negative_values, build_parser, flag_of, main
from fuzzyarm.cli._util import parse_vector
from fuzzyarm.infra.errors import InputError, ParseError


def test_help_lists_commands(capsys):
    assert main([]) == 0
    out = capsys.readouterr().out
    assert "reproduce" in out


def test_console_script_starts():
    proc = subprocess.run(
        [sys.executable, "-m", "fuzzyarm", "--version"], capture_output=True, text=True
    )
    assert proc.returncode == 0
    assert proc.stdout.startswith("fuzzyarm ")


@pytest.mark.parametrize(
    ("argv", "expected"),
    [
        (["--q0", "-2.0,2.2"], ["--q0=-2.0,2.2"]),
        (["--target", "-35,15"], ["--target=-35,15"]),
        (["--target", "-.5"], ["--target=-.5"]),
        (["--target=-35,15"], ["--target=-35,15"]),
        (["--json", "-h"], ["--json", "-h"]),
        (["-o", "-1"], ["-o", "-1"]),
    ],
)
def test_negative_vector_values(argv, expected):
    assert _join_negative_values(argv) == expected


def test_user_error_is_one_line_without_traceback(capsys):
    code = main(["reproduce", "--only", "nosuchstudy", "--out", "/tmp/fuzzyarm-unused"])
    err = capsys.readouterr().err
    assert code == 2
    assert err.startswith("fuzzyarm: error: unknown study 'nosuchstudy'")
    assert "Traceback" not in err


def test_library_errors_name_parameters_and_the_cli_its_flags(capsys, tmp_path):
    err = InputError("`scheme` applies to `method` fikm only; `t_set` too")
    assert err.parameter == "scheme" and err.parameters == ("scheme", "method", "t_set")
    flags = frozenset({"--scheme", "--method", "--executor", "--param"})
    assert err.spelled(lambda name: flag_of(name, flags)) == (
        "--scheme applies to --method fikm only; `t_set` too")  # no --t-set: unchanged
    assert flag_of("kind", flags) == "--executor" and flag_of("params", flags) == "--param"
    assert ParseError("got `x`", "f.fcl", 1, 2).parameters == ()  # quotes the file
    assert main(["reproduce", "--render-only", "--out", str(tmp_path)]) == 2
    assert capsys.readouterr().err.startswith("fuzzyarm: error: --render-only: no saved results")
    blocked = tmp_path / "a-file"
    blocked.write_text("")
    assert main(["flc", "examples", "--copy", str(blocked / "out")]) == 2
    assert capsys.readouterr().err.startswith(f"fuzzyarm: error: --copy {blocked / 'out'}: ")


def test_every_command_module_registers():
    parser = build_parser()
    assert parser.prog == "fuzzyarm"


def test_parse_vector():
    assert parse_vector("-2.0, 2.2", "q0") == [-2.0, 2.2]
    with pytest.raises(InputError, match="--q0"):
        parse_vector("1,x", "q0")
    with pytest.raises(InputError, match="finite"):
        parse_vector("nan,1", "q0")


def test_parse_error_names_location():
    err = ParseError("expected ';'", file="ctl.fcl", line=3, column=7)
    assert str(err) == "ctl.fcl:3:7: expected ';'"
    assert (err.line, err.column) == (3, 7)


def test_reader_closing_the_pipe_is_not_an_error(monkeypatch):
    class ClosedPipe:
        def write(self, text):
            raise BrokenPipeError(32, "Broken pipe")

        def flush(self):
            raise BrokenPipeError(32, "Broken pipe")

    monkeypatch.setattr(sys, "stdout", ClosedPipe())
    code = main(["flc", "eval", "joint1_error_only", "--input", "e=0.001"])
    assert code == 0
