"""Recomputes every trial's worst age from a surveil trace with pandas and
compares it with summary.json: the trace's sightings, read as a user
would read them, must give the summary's numbers.

    python3 tests/python/check_trace.py OUT   # OUT: `surveil run --trace --out OUT`

Prints one line per (variant, trial); exits 1 on any difference.

The max age of tick T is T minus the oldest cell's latest sighting before
T (or its initial last-seen tick), and a trial's worst age is the largest
max age over ticks warmup+1..ticks. A cell's age peaks just before each
new sighting (or at the last tick), so the worst age is the largest gap
between a cell's consecutive sightings that ends inside that window.
"""

import json
import sys
from pathlib import Path

import numpy as np
import pandas as pd


def worst_age(sightings, initial, cells, ticks, warmup):
    """The worst age of one trial from its sightings (tick, cell) and its
    initial last-seen ticks (cell, last_seen; cells not listed: 0)."""
    base = pd.DataFrame({"cell": np.arange(cells, dtype=np.int64), "tick": 0})
    base = base.set_index("cell")
    base.loc[initial["cell"].astype(np.int64), "tick"] = initial["last_seen"].to_numpy()
    seen = pd.concat(
        [base.reset_index(), sightings[["cell", "tick"]].astype(np.int64)],
        ignore_index=True,
    )
    seen = seen.drop_duplicates().sort_values(["cell", "tick"])
    nxt = seen.groupby("cell")["tick"].shift(-1).fillna(np.inf)
    end = np.minimum(nxt.to_numpy(), ticks)
    start = min(max(warmup, 0), ticks - 1) + 1
    gap = end - seen["tick"].to_numpy()
    keep = (end > seen["tick"].to_numpy()) & (end >= start)
    return int(gap[keep].max())


def main(out):
    out = Path(out)
    summary = json.loads((out / "summary.json").read_text())
    manifest = json.loads((out / "trace" / "manifest.json").read_text())
    cells = manifest["grid"]["nx"] * manifest["grid"]["ny"]
    # One line per table: every variant's and trial's rows.
    sightings = pd.read_parquet(out / "trace" / "sightings")
    initial = pd.read_parquet(out / "trace" / "initial")
    bad = 0
    for v in summary["variants"]:
        for trial, expected in enumerate(v["worst_ages"]):
            pick = lambda df: df[(df["variant"] == v["name"]) & (df["trial"] == trial)]
            got = worst_age(
                pick(sightings), pick(initial), cells, manifest["ticks"], manifest["warmup"]
            )
            verdict = "ok" if got == expected else "DIFFERS"
            bad += got != expected
            print(f"{v['name']} trial {trial}: worst age {got} from the trace, {expected} in summary.json: {verdict}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
