"""panelbot.trajectory.quintic."""
