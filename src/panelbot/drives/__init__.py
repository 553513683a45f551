"""panelbot.drives."""
