"""Synthetic demo world: procedural objects and the simulated demonstrations on them."""
