"""Visualisation layer: the report's figures (matplotlib), the Rerun recordings of the dataset
and of every path (``recording_*``, with their blueprints), and the report page."""
