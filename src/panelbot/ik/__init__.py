"""panelbot.ik.solver."""
