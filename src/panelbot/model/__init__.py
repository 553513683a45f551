"""panelbot.model."""
