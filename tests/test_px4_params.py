"""Airframes from PX4 control-allocator parameters, in all three carriers."""

from __future__ import annotations

import json

import numpy as np
import pytest

from conftest import REPO
from mixer_py import AirframeError, allocation_matrix, load_airframe

ULOG = REPO.parent / "shared" / "reference" / "ulog"
TAGS = ["quad_x_fmuv6c_v1.16", "quad_sitl_v1.15dev"]


def px4_effectiveness_flu(params: dict[str, float]) -> np.ndarray:
    """PX4's rotor effectiveness as PX4 defines it (FRD: moment = CT p x a - CT KM a,
    thrust = CT a), flipped to FLU, in Gamma_B's row order (force first)."""
    flip = np.diag([1.0, -1.0, -1.0])
    columns = []
    for i in range(int(params["CA_ROTOR_COUNT"])):
        a = np.array([params[f"CA_ROTOR{i}_A{c}"] for c in "XYZ"])
        a = a / np.linalg.norm(a)
        p = np.array([params[f"CA_ROTOR{i}_P{c}"] for c in "XYZ"])
        ct, km = params[f"CA_ROTOR{i}_CT"], params[f"CA_ROTOR{i}_KM"]
        moment, thrust = ct * np.cross(p, a) - ct * km * a, ct * a
        columns.append(np.concatenate([flip @ thrust, flip @ moment]))
    return np.column_stack(columns)


@pytest.mark.parametrize("tag", TAGS)
def test_json_sidecar_gives_px4s_effectiveness(tag):
    params = json.loads((ULOG / f"{tag}.json").read_text())["params"]
    airframe = load_airframe(ULOG / f"{tag}.json")
    assert airframe.source_format == "px4-params"
    assert airframe.rotor_count == params["CA_ROTOR_COUNT"]
    np.testing.assert_allclose(allocation_matrix(airframe), px4_effectiveness_flu(params),
                               atol=1e-12)  # fmt: skip


@pytest.mark.parametrize("tag", TAGS)
def test_param_set_and_qgc_files_give_the_same_airframe(tmp_path, tag):
    params = json.loads((ULOG / f"{tag}.json").read_text())["params"]
    nsh = tmp_path / "vehicle.txt"
    nsh.write_text("# saved\n" + "".join(f"param set {k} {v}\n" for k, v in params.items()))
    qgc = tmp_path / "vehicle.params"
    qgc.write_text("# Onboard parameters\n"
                   + "".join(f"1\t1\t{k}\t{v}\t9\n" for k, v in params.items()))  # fmt: skip
    expected = allocation_matrix(load_airframe(ULOG / f"{tag}.json"))
    for path in (nsh, qgc):
        np.testing.assert_array_equal(allocation_matrix(load_airframe(path)), expected)


def test_reversible_bitmask(tmp_path):
    params = json.loads((ULOG / f"{TAGS[0]}.json").read_text())["params"]
    path = tmp_path / "rev.json"
    path.write_text(json.dumps({"params": {**params, "CA_R_REV": 5}}))
    rotors = load_airframe(path).rotors
    assert [r.reversible for r in rotors] == [True, False, True, False]
    assert rotors[0].omega_min == -1.0 and rotors[1].omega_min == 0.0


@pytest.mark.parametrize(("text", "message"), [
    ("param set CA_ROTOR_COUNT 2\nparam set CA_ROTOR0_PX 1\n",
     "key 'CA_ROTOR0_PY': missing required parameter"),
    ("param set MC_AIRMODE 0\n", "key 'CA_ROTOR_COUNT': missing required parameter"),
    ("param set CA_ROTOR_COUNT two\n", "key 'CA_ROTOR_COUNT': must be a number, got 'two'"),
    ("param set CA_ROTOR_COUNT 2.5\n", "must be a whole number 1..12"),
    ("param set CA_ROTOR_COUNT 1\nparam set CA_ROTOR0_PX nan\nparam set CA_ROTOR0_PY 0\n",
     "key 'CA_ROTOR0_PX': must be finite"),
])  # fmt: skip
def test_bad_parameter_files(tmp_path, text, message):
    path = tmp_path / "bad.params"
    path.write_text(text)
    with pytest.raises(AirframeError) as info:
        load_airframe(path)
    assert str(info.value).startswith(f"{path}: ")
    assert message in str(info.value)
