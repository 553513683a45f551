import numpy as np

import panelbot
from panelbot.plots.path import draw_path


def test_draws_a_png(tmp_path):
    robot = panelbot.load_robot()
    q = np.linspace([0.1, 0.5, 1.0, -0.5, -1.5, 0.0], [0.3, -0.5, 1.5, 0.5, -1.2, 0.5], 40)
    out = tmp_path / "arm.png"
    draw_path(robot, q, out, poses=5, title="test")
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and out.stat().st_size > 10_000
