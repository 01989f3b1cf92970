"""``harness export DIR --format csv|parquet``: the database's tables as files."""

from __future__ import annotations

from pathlib import Path

from planharness.results.store import DB_NAME, ResultStore


def export(out_dir: str | Path, fmt: str, to: Path | None = None) -> list[Path]:
    """Write runs (tidy, one row per run), convergence, steps, scenarios and campaigns.

    Only the runs of the suite's current expansion are exported, as reports show them.
    """
    out = Path(out_dir)
    target = to if to is not None else out / "export"
    target.mkdir(parents=True, exist_ok=True)
    with ResultStore(out / DB_NAME, create=False) as store:
        frames = {"runs": store.runs(), "convergence": store.convergence(),
                  "steps": store.steps(),
                  "scenarios": store.scenarios().drop(columns=["occ"]),
                  "campaigns": store.campaigns(), "columns": store.columns()}
    files = []
    for name, frame in frames.items():
        path = target / f"{name}.{fmt}"
        if fmt == "csv":
            frame.to_csv(path, index=False)
        else:
            frame.to_parquet(path, index=False)
        files.append(path)
    return files
