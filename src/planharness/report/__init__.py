"""Figures and reports. Each figure function takes data and returns a Figure; it writes nothing."""
