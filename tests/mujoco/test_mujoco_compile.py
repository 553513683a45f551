"""MuJoCo plumbing: warnings caught (not printed), compiler warnings as errors, missing extra."""

import sys

import numpy as np
import pytest

from panelbot import load_robot
from panelbot.exceptions import ModelError
from panelbot.mujoco._compile import (
    collect_mujoco_warnings,
    compile_xml,
    import_mujoco,
    runtime_warnings,
)
from panelbot.mujoco.model import arm_for_robot

mujoco = pytest.importorskip("mujoco")


def test_runtime_warnings_are_caught_not_printed(tmp_path, monkeypatch, capfd):
    monkeypatch.chdir(tmp_path)  # MuJoCo's default handler would write MUJOCO_LOG.TXT here
    arm = arm_for_robot(load_robot())
    data = arm.new_data()
    data.qpos[0] = np.nan
    with collect_mujoco_warnings() as messages:
        mujoco.mj_step(arm.model, data)
    assert any("QPOS" in message for message in messages)
    assert runtime_warnings(data) == ["mjWARN_BADQPOS: 1"]
    assert capfd.readouterr().out == "" and not list(tmp_path.iterdir())


def test_compiler_warning_is_an_error():
    # An empty flex warns at compile time ("is not rigid"), as in MuJoCo's own specs_test.
    flex = (
        '<mujoco><worldbody><flexcomp name="f" type="grid" count="3 3 1" '
        'spacing=".05 .05 .05" radius=".01" dim="2"/></worldbody></mujoco>'
    )
    with pytest.raises(ModelError, match="MuJoCo warns"):
        compile_xml(flex)
    assert compile_xml(flex, strict=False).nflex == 1


def test_missing_mujoco_is_one_line(monkeypatch):
    monkeypatch.setitem(sys.modules, "mujoco", None)
    with pytest.raises(ModelError, match=r"pip install 'panelbot\[mujoco\]'"):
        import_mujoco()
