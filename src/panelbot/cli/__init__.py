"""panelbot.cli."""
