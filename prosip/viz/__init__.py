"""Visualisation layer: report figures (matplotlib) and, later, Rerun recordings."""
