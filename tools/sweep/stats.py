"""Statistics shared by the experiments."""
from __future__ import annotations

import math


def versus(a: dict, b: dict, higher_better: bool = True) -> str:
    """a against b ({"mean", "std", "n"}): better or worse when the means
    differ by more than twice the standard error of the difference,
    otherwise no clear difference."""
    if not a["n"] or not b["n"]:
        return "no completed trial"
    if a.get("mean") is None or b.get("mean") is None or a["n"] < 2 or b["n"] < 2:
        return "not enough trials"
    se = math.sqrt(a["std"] ** 2 / a["n"] + b["std"] ** 2 / b["n"])
    d = a["mean"] - b["mean"]
    if abs(d) <= 2 * se:
        return "no clear difference"
    return "better" if (d > 0) == higher_better else "worse"


def fall_share(stats: dict) -> dict:
    """The share of trials that fell as the mean of a 0/1 outcome, for versus."""
    p = stats["fell"] / stats["trials"] if stats["trials"] else None
    return {"mean": p, "std": math.sqrt(p * (1 - p)) if p is not None else None, "n": stats["trials"]}
