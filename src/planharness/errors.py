"""Errors a user can cause.

Every error a user can cause (a bad file, an unknown planner or parameter, a start inside an
obstacle, an unreachable goal) is a :class:`UserError`. Its message is one line that names what
was wrong and what would be valid; the CLI prints it and exits with status 2, without a traceback.
"""

from __future__ import annotations


class UserError(Exception):
    """A mistake in the user's input, reported as one line (CLI exit status 2)."""


class MapFormatError(UserError):
    """A map file that cannot be read: names the file, the line or key, and what is valid."""


class QueryError(UserError):
    """A start or goal that is off the map, inside an obstacle, or not connected to the other."""


class ConfigError(UserError):
    """An unknown planner id, an unknown parameter, or a parameter value out of range."""


class PluginError(UserError):
    """A plugin that cannot be loaded or that registers an id another distribution already has."""
