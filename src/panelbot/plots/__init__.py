"""panelbot.plots."""
