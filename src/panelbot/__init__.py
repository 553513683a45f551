"""panelbot: dynamic model and analysis toolkit of a 6-DoF panel-wiring arm."""

from panelbot.exceptions import InputError, ModelError, PanelbotError

__all__ = ["InputError", "ModelError", "PanelbotError", "load_robot"]
__version__ = "0.1.0"


def load_robot(path=None, armature=None, **xacro_args):
    """Load a robot; see :func:`panelbot.model.loading.load_robot`."""
    # Imported on first call, so that ``import panelbot`` (e.g. for its exceptions) stays light.
    from panelbot.model.loading import load_robot as _load_robot

    return _load_robot(path, armature=armature, **xacro_args)
