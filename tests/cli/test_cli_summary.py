"""``panelbot`` (the model summary): the console script, ``python -m panelbot`` and its import."""

import subprocess
import sys
import tomllib
from pathlib import Path

from panelbot.cli import summary
from panelbot.model.loading import bundled_urdf_path
from panelbot.model.summary import model_summary

ROOT = Path(__file__).resolve().parents[2]


def test_main_prints_the_model_summary(capsys):
    assert summary.main([]) == 0
    text = bundled_urdf_path().read_text(encoding="utf-8")
    assert capsys.readouterr().out == model_summary(text, source="panelbot.urdf.xacro") + "\n"


def test_python_dash_m_panelbot_is_the_console_script():
    scripts = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    assert scripts["project"]["scripts"]["panelbot"] == "panelbot.cli.summary:main"
    done = subprocess.run(
        [sys.executable, "-m", "panelbot", "--model", str(bundled_urdf_path())],
        capture_output=True,
        text=True,
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith("robot panelbot")


def test_importing_the_main_module_loads_no_command():
    code = "import sys, panelbot.__main__; print(sorted(m for m in sys.modules if '.cli' in m))"
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    assert done.stdout.strip() == "[]"
