"""How numbers are written in results/REPORT.md's tables."""
from __future__ import annotations


def fmt(x, nd=1):
    return "-" if x is None else f"{x:.{nd}f}"


def ms(d, nd=1):
    """A {"mean", "std"} as "mean +- sd"."""
    if not d or d.get("mean") is None:
        return "-"
    return f"{d['mean']:.{nd}f} +- {d['std']:.{nd}f}"


def diff(measured, paper, nd=1):
    if measured is None or paper is None:
        return "-"
    return f"{measured - paper:+.{nd}f}"


def pct(rate):
    return "-" if rate is None else f"{rate * 100:.0f} %"


def falls(row: dict | None) -> str:
    """fell/trials, with the median robot time of the falls."""
    if not row:
        return "-"
    when = f" (median {row['fall_median_s'] / 60:.1f} min)" if row.get("fall_median_s") is not None else ""
    return f"{row['fell']}/{row['trials']}{when}"
