"""Bad airframe input: one clear message naming the file, the rotor and the key;
`mixer-py` exits with status 2 and prints no traceback."""

from __future__ import annotations

import subprocess
import sys

import pytest

from mixer_py import AirframeError, load_airframe

VALID = """\
name = "test"
[body]
mass = 1.2
Ixx = 0.01
Iyy = 0.01
Izz = 0.02
[propulsion]
k_f = 8e-6
k_tau = 1e-7
omega_max = 900.0
[[rotors]]
name = "front"
chi = 0.0
l = 0.2
spin = "CW"
[[rotors]]
name = "left"
chi = 90.0
l = 0.2
spin = "CCW"
[[rotors]]
name = "back"
position = [-0.2, 0.0, 0.0]
axis = [0.0, 0.0, 1.0]
spin = "CW"
[[rotors]]
name = "right"
chi = -90.0
l = 0.2
spin = "CCW"
"""


def mutate(old: str, new: str) -> str:
    assert old in VALID, old
    return VALID.replace(old, new, 1)


# (case id, file text, expected pieces of the message: rotor label or None, key, reason)
CASES = [
    ("missing-key", mutate('spin = "CCW"\n[[rotors]]\nname = "back"', '[[rotors]]\nname = "back"'),
     "rotor 2 ('left')", "'spin'", "missing required key"),
    ("missing-body-key", mutate("mass = 1.2\n", ""), None, "'body.mass'", "missing required key"),
    ("unknown-rotor-key", mutate('name = "left"\n', 'name = "left"\nspinn = "CW"\n'),
     "rotor 2 ('left')", "'spinn'", "unknown key"),
    ("unknown-body-key", mutate("mass = 1.2\n", "mass = 1.2\nmas = 1.0\n"),
     None, "'body.mas'", "unknown key"),
    ("unknown-top-key", mutate('name = "test"\n', 'name = "test"\nrotor = 3\n'),
     None, "'rotor'", "unknown key"),
    ("wrong-type", mutate("mass = 1.2", 'mass = "heavy"'),
     None, "'body.mass'", "must be a number, got str"),
    ("wrong-type-rotor", mutate("chi = 90.0", 'chi = "north"'),
     "rotor 2 ('left')", "'chi'", "must be a number"),
    ("bool-not-number", mutate("l = 0.2\nspin = \"CCW\"", "l = true\nspin = \"CCW\""),
     "rotor 2 ('left')", "'l'", "must be a number, got bool"),
    ("nan", mutate("k_f = 8e-6", "k_f = nan"), None, "'propulsion.k_f'", "must be finite"),
    ("inf", mutate("omega_max = 900.0", "omega_max = inf"),
     None, "'propulsion.omega_max'", "must be finite"),
    ("nan-in-vector", mutate("position = [-0.2, 0.0, 0.0]", "position = [-0.2, nan, 0.0]"),
     "rotor 3 ('back')", "'position'", "finite"),
    ("zero-mass", mutate("mass = 1.2", "mass = 0.0"), None, "'body.mass'", "must be positive"),
    ("negative-mass", mutate("mass = 1.2", "mass = -1.2"),
     None, "'body.mass'", "must be positive"),
    ("zero-inertia", mutate("Iyy = 0.01", "Iyy = 0"), None, "'body.Iyy'", "must be positive"),
    ("indefinite-inertia", mutate("Izz = 0.02", "Izz = 0.02\nIxy = 0.5"),
     None, "'body.Ixy'", "not positive definite"),
    ("zero-k_f", mutate("k_f = 8e-6", "k_f = 0.0"),
     None, "'propulsion.k_f'", "must be positive"),
    ("negative-k_f-per-rotor", mutate('name = "back"\n', 'name = "back"\nk_f = -1e-6\n'),
     "rotor 3 ('back')", "'k_f'", "must be positive"),
    ("omega-min-above-max", mutate("omega_max = 900.0", "omega_max = 900.0\nomega_min = 900.0"),
     None, "'propulsion.omega_min'", "must be below omega_max"),
    ("omega-min-above-max-per-rotor",
     mutate('name = "right"\n', 'name = "right"\nomega_max = 100.0\nomega_min = 200.0\n'),
     "rotor 4 ('right')", "'omega_min'", "must be below omega_max"),
    ("negative-omega-min", mutate("omega_max = 900.0", "omega_max = 900.0\nomega_min = -10.0"),
     None, "'propulsion.omega_min'", "unless reversible"),
    ("no-rotors", VALID.split("[[rotors]]")[0], None, "'rotors'", "at least one"),
    ("zero-axis", mutate("axis = [0.0, 0.0, 1.0]", "axis = [0.0, 0.0, 0.0]"),
     "rotor 3 ('back')", "'axis'", "zero length"),
    ("short-axis", mutate("axis = [0.0, 0.0, 1.0]", "axis = [0.0, 1.0]"),
     "rotor 3 ('back')", "'axis'", "array of 3 numbers"),
    ("same-position", mutate("position = [-0.2, 0.0, 0.0]", "position = [0.0, 0.2, 0.0]"),
     "rotor 3 ('back')", "'position'", "same position as rotor 2 ('left')"),
    ("duplicate-name", mutate('name = "right"', 'name = "front"'),
     "rotor 4 ('front')", "'name'", "duplicate rotor name (rotor 1 has it too)"),
    ("bad-spin",
     mutate('spin = "CW"\n[[rotors]]\nname = "left"', 'spin = "cw"\n[[rotors]]\nname = "left"'),
     "rotor 1 ('front')", "'spin'", "must be one of CW, CCW"),
    ("mixed-forms", mutate('name = "back"\n', 'name = "back"\nchi = 180.0\n'),
     "rotor 3 ('back')", "'position'", "use one form"),
    ("k_f-and-C_T", mutate("k_f = 8e-6", "k_f = 8e-6\nC_T = 0.1\nradius = 0.1"),
     None, "'propulsion.k_f'", "give k_f or C_T, not both"),
    ("C_T-without-radius", mutate("k_f = 8e-6", "C_T = 0.1"),
     None, "'propulsion.radius'", "C_T needs the radius"),
    ("no-k_f-anywhere", mutate("k_f = 8e-6\n", ""),
     "rotor 1 ('front')", "'k_f'", "missing required key (give k_f or C_T)"),
    ("not-toml", "this is [not toml\n", None, None, "not valid TOML"),
    ("not-utf8", b"\xff\xfe\x00mass".decode("latin-1"), None, None, "not valid TOML"),
]  # fmt: skip


@pytest.mark.parametrize(("text", "rotor", "key", "reason"), [c[1:] for c in CASES],
                         ids=[c[0] for c in CASES])  # fmt: skip
def test_bad_airframe_gets_one_clear_message(write_airframe, text, rotor, key, reason):
    path = write_airframe(text, "bad.toml")
    with pytest.raises(AirframeError) as info:
        load_airframe(path)
    message = str(info.value)
    assert message.startswith(str(path) + ": ")
    if rotor is not None:
        assert f": {rotor}: " in message
    else:
        assert "rotor " not in message.split(": ")[1]
    if key is not None:
        assert f"key {key}" in message
    assert reason in message


def test_the_valid_base_file_is_valid(write_airframe):
    airframe = load_airframe(write_airframe(VALID))
    assert airframe.rotor_names == ["front", "left", "back", "right"]


def test_missing_file():
    with pytest.raises(AirframeError, match=r"^nowhere/none\.toml: no such file$"):
        load_airframe("nowhere/none.toml")


def test_bad_px4_geometry_names_rotor_and_key(write_airframe):
    text = (
        '[info]\nkey = "4x"\ndescription = "d"\n[rotor_default]\naxis = [0.0, 0.0, -1.0]\n'
        'Ct = 1.0\nCm = 0.05\n[[rotors]]\nname = "a"\nposition = [1.0, 0.0, 0.0]\n'
        'direction = "CW"\n[[rotors]]\nname = "b"\nposition = [0.0, 1.0, 0.0]\n'
        'direction = "sideways"\n'
    )
    with pytest.raises(AirframeError, match=r"rotor 2 \('b'\): key 'direction': must be one of"):
        load_airframe(write_airframe(text, "px4.toml"))


def run_cli(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "mixer_py", *args], capture_output=True, text=True, check=False
    )


CLI_CASES = [c for c in CASES if c[0] in ("missing-key", "nan", "no-rotors", "not-toml")]


@pytest.mark.parametrize(("text", "rotor", "key", "reason"), [c[1:] for c in CLI_CASES],
                         ids=[c[0] for c in CLI_CASES])  # fmt: skip
def test_cli_exits_2_with_one_line_and_no_traceback(write_airframe, text, rotor, key, reason):
    path = write_airframe(text, "bad.toml")
    result = run_cli("info", str(path))
    assert result.returncode == 2
    assert result.stdout == ""
    assert "Traceback" not in result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1
    assert lines[0].startswith(f"mixer-py: error: {path}: ")
    assert reason in lines[0]


def test_cli_usage_errors_exit_2():
    assert run_cli("info").returncode == 2
    assert run_cli("frobnicate").returncode == 2
    missing = run_cli("info", "does/not/exist.toml")
    assert missing.returncode == 2
    assert missing.stderr.strip() == "mixer-py: error: does/not/exist.toml: no such file"
