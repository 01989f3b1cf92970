"""Running plans: executors (and, with the suites issue, the suite runner)."""
