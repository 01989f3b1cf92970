"""Building planner ``Config`` dataclasses from user values, with one-line errors.

Used by ``harness plan --set KEY=VALUE`` and by suites: an unknown key names the valid keys, a
wrong type names the expected one, and a value the dataclass's ``__post_init__`` rejects is
reported with the planner id and the key.
"""

from __future__ import annotations

import dataclasses
import tomllib
import types
import typing
from collections.abc import Mapping
from typing import Any, Literal, get_args, get_origin

from planharness.errors import ConfigError


def parse_value(text: str) -> Any:
    """A ``--set`` value as a TOML literal (``0.3``, ``8``, ``true``, ``"x"``, ``[1, 2]``);
    anything that is not valid TOML is taken as a bare string."""
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text


def parse_assignments(items: list[str], where: str = "--set") -> dict[str, Any]:
    """``["k=0.3", "n=50"]`` -> ``{"k": 0.3, "n": 50}``."""
    out: dict[str, Any] = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            raise ConfigError(f"{where} {item!r}: expected KEY=VALUE")
        out[key.strip()] = parse_value(value.strip())
    return out


def config_fields(config_cls: type[Any]) -> dict[str, dataclasses.Field[Any]]:
    return {f.name: f for f in dataclasses.fields(config_cls) if f.init}


def build_config(config_cls: type[Any], params: Mapping[str, Any], owner: str,
                 where: str = "") -> Any:
    """``config_cls(**params)``, checked key by key.

    Parameters
    ----------
    config_cls : dataclass type
    params : mapping
    owner : str
        The planner id, for messages.
    where : str
        Where the values came from (``"--set"``, ``"suite.toml: planner[2].params"``).
    """
    prefix = f"{where}: " if where else ""
    fields = config_fields(config_cls)
    hints = typing.get_type_hints(config_cls)
    values = {}
    for key, value in params.items():
        if key not in fields:
            valid = ", ".join(sorted(fields)) or "none (it takes no parameters)"
            raise ConfigError(f"{prefix}planner {owner!r} has no parameter {key!r}; valid: {valid}")
        values[key] = _coerce(hints[key], value, owner, key, prefix)
    try:
        return config_cls(**values)
    except (ValueError, TypeError) as exc:
        raise ConfigError(f"{prefix}planner {owner!r}: {exc}") from None


def _coerce(hint: Any, value: Any, owner: str, key: str, prefix: str) -> Any:
    ok, coerced = _match(hint, value)
    if ok:
        return coerced
    raise ConfigError(f"{prefix}planner {owner!r} parameter {key!r} = {value!r}: expected "
                      f"{describe_type(hint)}")


def _match(hint: Any, value: Any) -> tuple[bool, Any]:
    origin = get_origin(hint)
    if hint is Any:
        return True, value
    if origin is Literal:
        choices = get_args(hint)
        return (value in choices and type(value) in {type(c) for c in choices}), value
    if origin in (typing.Union, types.UnionType):
        for arg in get_args(hint):
            ok, coerced = _match(arg, value)
            if ok:
                return True, coerced
        return False, value
    if hint is type(None):
        return value is None, value
    if hint is bool:
        return isinstance(value, bool), value
    if hint is int:
        return isinstance(value, int) and not isinstance(value, bool), value
    if hint is float:
        if isinstance(value, int | float) and not isinstance(value, bool):
            return True, float(value)
        return False, value
    if hint is str:
        return isinstance(value, str), value
    if origin in (tuple, list):
        if not isinstance(value, list | tuple):
            return False, value
        args = [a for a in get_args(hint) if a is not Ellipsis]
        items = []
        for item in value:
            ok, coerced = _match(args[0], item) if args else (True, item)
            if not ok:
                return False, value
            items.append(coerced)
        return True, tuple(items) if origin is tuple else items
    return isinstance(value, hint) if isinstance(hint, type) else True, value


def describe_type(hint: Any) -> str:
    """A human-readable name of a type hint, for messages and ``harness list``."""
    origin = get_origin(hint)
    if origin is Literal:
        return "one of " + ", ".join(repr(c) for c in get_args(hint))
    if origin in (typing.Union, types.UnionType):
        return " or ".join(describe_type(a) for a in get_args(hint))
    if hint is type(None):
        return "none"
    if origin in (tuple, list):
        args = [describe_type(a) for a in get_args(hint) if a is not Ellipsis]
        return f"a list of {args[0]}" if args else "a list"
    return {bool: "true or false", int: "an integer", float: "a number", str: "a string"}.get(
        hint, getattr(hint, "__name__", str(hint)))
