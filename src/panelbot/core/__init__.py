"""panelbot.core."""
