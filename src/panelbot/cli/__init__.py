"""The command-line layer: one module per console script, on top of every other layer.

=========================  ==========================  =====================================
console script             module                      job
=========================  ==========================  =====================================
``panelbot``               :mod:`.summary`             print a model's joints, masses, check
``panelbot-torques``       :mod:`.torques`             efforts and motor check along a CSV
``panelbot-trajectory``    :mod:`.trajectory`          plan a via-point trajectory (TOML)
``panelbot-singularities`` :mod:`.singularities`       find and explain singular sets
``panelbot-export``        :mod:`.export`              write the MJCF and/or expanded URDF
=========================  ==========================  =====================================

Each module has ``build_parser()`` and ``main(argv=None) -> int``; :mod:`._common` holds what
they share (one-line errors and exit codes, the output checks made before any work, the model
options ``--model``/``--arg``/``--allow-inconsistent``). The ``main`` functions are exported
here under the command's name (``torques_main``, ...), imported on first use so that starting
one command does not import the others. Nothing outside this package imports it.
"""

from __future__ import annotations

from collections.abc import Callable

__all__ = ["export_main", "singularities_main", "summary_main", "torques_main", "trajectory_main"]


def __getattr__(name: str) -> Callable[[list[str] | None], int]:
    # Imported on first use: ``import panelbot.cli.torques`` runs this package's __init__
    # first, and an eager import here would load every other command with it.
    if name == "export_main":
        from panelbot.cli.export import main
    elif name == "singularities_main":
        from panelbot.cli.singularities import main
    elif name == "summary_main":
        from panelbot.cli.summary import main
    elif name == "torques_main":
        from panelbot.cli.torques import main
    elif name == "trajectory_main":
        from panelbot.cli.trajectory import main
    else:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    return main
