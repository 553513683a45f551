"""panelbot.singularity.measures."""
