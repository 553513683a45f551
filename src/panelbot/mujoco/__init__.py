"""panelbot.mujoco."""
