"""Results: the SQLite store written by the driver, provenance, and export."""
