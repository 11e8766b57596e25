#!/usr/bin/python3
"""The table of both failure rules for a `boomsph paper` output folder.

    /usr/bin/python3 scripts/both_rules.py runs/paper094 [runs/consistent094 ...]

For each folder, reads paper.json and each run's summary.json and prints a Markdown table: the
paper's outcome, the loss-rate verdict (the default rule), its gross-loss time, the escaped
share, the escaped-fraction rule's verdict, and whether each agrees with the paper. A run that
went unstable, or whose oil never reached the boom, is shown as such.
"""
import json
import os
import sys


def words(v):
    """A verdict of summary.json's `verdicts` as 'fails at T s; modes' or 'held'."""
    if v is None:
        return "—"
    if v.get("verdict") == "failed":
        modes = ", ".join(m.replace("_", " ") for m in v.get("failure_mode", []))
        t = v.get("failure_time")
        at = f" at {t:.2f} s" if t is not None else ""
        return f"fails{at}; {modes}" if modes else f"fails{at}"
    return v.get("verdict", "—")


def agrees(v, paper_failed):
    if v is None or v.get("verdict") not in ("failed", "held"):
        return "—"
    return "yes" if (v["verdict"] == "failed") == paper_failed else "**no**"


def table(folder):
    p = json.load(open(os.path.join(folder, "paper.json")))
    print(f"{folder} ({p['model']} model; overrides: {', '.join(p['overrides']) or 'none'})\n")
    print("| run | the paper | loss rate (default) | gross loss at (s) | escaped | escaped fraction's rule | agrees (loss rate / fraction) |")
    print("|---|---|---|---|---|---|---|")
    for r in p["runs"]:
        name = r["name"]
        path = os.path.join(folder, name, "summary.json")
        if not os.path.exists(path):
            print(f"| {name} | {r['paper_outcome']} | {r['verdict_words']} (exit {r['exit_status']}) | — | — | — | — |")
            continue
        s = json.load(open(path))
        v = s.get("verdicts", {})
        lr, ef = v.get("loss_rate"), v.get("escaped_fraction")
        g = s.get("gross_loss_time")
        esc = s.get("oil_escaped_fraction")
        pf = bool(r["paper_failed"])
        print(f"| {name} | {r['paper_outcome']} | {words(lr)} | {'—' if g is None else f'{g:.2f}'} | "
              f"{'—' if esc is None else f'{100 * esc:.1f}%'} | {words(ef)} | {agrees(lr, pf)} / {agrees(ef, pf)} |")
    print()


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    for f in sys.argv[1:]:
        table(f)
