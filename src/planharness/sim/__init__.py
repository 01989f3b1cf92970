"""Closed-loop simulation: unicycle robot, moving discs, the episode loop and its step log."""
