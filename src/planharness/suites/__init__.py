"""Suites: declarative TOML experiments, validated in full before any run (docs/suites.md)."""
