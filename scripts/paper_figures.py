#!/usr/bin/python3
"""The paper's Figures 4-7 drawn from boomsph's runs (issue 29): one PNG a figure, one column a
run of that figure, one row a stage, each panel the stretch of the flume the boom travels
(x = 2-14 m, from the bottom to above the float: oil, water, the boom and the water's velocity) drawn by `boomsph picture` from the run's snapshots.

    /usr/bin/python3 scripts/paper_figures.py \\
        --runs runs/p047 [--runs runs/p094 ...] --out docs/paper --prefix literal --boomsph build/release/boomsph

`--runs` folders are `boomsph paper` output folders, finest first: each run is drawn from the
first folder in which it finished, else from the first that holds its snapshots (a run that went
unstable: its last snapshot before it stopped), and its panel says which spacing it is.

The paper gives no times for its "typical instants", so the stages are read from each run's
timeseries.csv:
  - poured: the inlet has released all its oil (the first output with oil_not_released = 0, and
    not before the case's inlet.duration);
  - meeting: the boom meets the slick (the first output after that with oil at the boom's face,
    slick_face_thickness > 0); for a run whose oil never reaches the face, half-way to the end;
  - outcome: 1.5 s after the failure (first loss, or the time the boom went under), or the run's
    last output for a run that held or stopped.
Writes OUT/PREFIX-fig4.png ... PREFIX-fig7.png and OUT/PREFIX-figures.json (for each run: the
folder, dx, verdict and the three instants).
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys
import tempfile

FIGURES = {
    "fig4": ["fig4-light", "fig4-heavy"],
    "fig5": ["fig5-u03", "fig5-u07"],
    "fig6": ["fig6-minus30", "fig6-plus30"],
    "fig7": ["fig7-calm", "fig7-waves"],
}
STAGES = ["poured", "meeting", "outcome"]
# the stretch of the flume the boom travels (x = 2-14 m, the cases' output.zoom), from the flume's
# bottom to above the float: a heavy oil taken under the skirt sinks to the bottom
VIEW = "2,14,0,3.2"


def fail(msg):
    sys.exit(f"paper_figures.py: {msg}")


def load_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except (OSError, ValueError):
        return None


def read_series(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows:
        fail(f"{path}: no rows")
    return rows


def number(row, key):
    try:
        v = float(row.get(key, "nan"))
    except ValueError:
        return math.nan
    return v


def pick_run(folders, name):
    """The first folder where the run finished, else the first holding its snapshots."""
    held = None
    for d in folders:
        rd = os.path.join(d, name)
        if not os.path.exists(os.path.join(rd, "snapshots.pvd")):
            continue
        s = load_json(os.path.join(rd, "summary.json"))
        if s and s.get("status") == "finished":
            return rd, s
        if held is None:
            held = (rd, s)
    if held is None:
        fail(f"{name}: no run with snapshots in {', '.join(folders)}")
    return held


def inlet_duration(rd):
    """The run's inlet.duration (s) from its case.toml (0 if it has none)."""
    try:
        import tomllib
        with open(os.path.join(rd, "case.toml"), "rb") as f:
            return float(tomllib.load(f).get("inlet", {}).get("duration", 0.0))
    except (OSError, ValueError, ImportError):
        return 0.0


def instants(rd, summary):
    rows = read_series(os.path.join(rd, "timeseries.csv"))
    t = [number(r, "t") for r in rows]
    end = t[-1]
    poured = next((t[i] for i, r in enumerate(rows)
                   if number(r, "oil_released") > 0 and number(r, "oil_not_released") <= 0), t[0])
    # a coarse inlet releases its one row at once: the pour still lasts inlet.duration
    poured = max(poured, min(inlet_duration(rd), end))
    meet = next((t[i] for i, r in enumerate(rows)
                 if t[i] > poured and number(r, "slick_face_thickness") > 0), None)
    if meet is None:
        meet = 0.5 * (poured + end)
    fail_t = summary.get("failure_time") if summary else None
    if summary and summary.get("failed") and fail_t is not None:
        outcome = min(float(fail_t) + 1.5, end)
    else:
        outcome = end
    # three distinct instants in order (a boom that sinks fails before the oil is poured)
    out = sorted([poured, meet, outcome])
    return dict(zip(STAGES, out)), end


def merged_record(path, record):
    """The figures record at path (if any) with record's runs put in: --only redraws some figures."""
    old = load_json(path) or {}
    old.update(record)
    return old


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--boomsph", required=True, help="the boomsph executable")
    ap.add_argument("--runs", action="append", required=True, help="a `boomsph paper` output folder (finest first)")
    ap.add_argument("--out", required=True, help="output folder (e.g. docs/paper)")
    ap.add_argument("--prefix", required=True, help="file prefix (e.g. literal, consistent)")
    ap.add_argument("--width", type=int, default=700, help="width of one panel, pixels (default 700)")
    ap.add_argument("--only", action="append", choices=sorted(FIGURES),
                    help="draw only this figure (repeatable); the others' PNGs and records are kept")
    a = ap.parse_args()
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.image as mpimg
    import matplotlib.pyplot as plt

    os.makedirs(a.out, exist_ok=True)
    record = {}
    with tempfile.TemporaryDirectory() as tmp:
        for fig, names in FIGURES.items():
            if a.only and fig not in a.only:
                continue
            panels = []
            for name in names:
                rd, s = pick_run(a.runs, name)
                when, end = instants(rd, s)
                dx = s.get("dx") if s else None
                if dx is None:
                    case = load_json(os.path.join(rd, "run.json")) or {}
                    dx = next((o.split("=", 1)[1] for o in case.get("overrides", []) if o.startswith("resolution.dx=")), "?")
                status = s.get("verdict") if s else "unstable (no verdict)"
                record[name] = {"run": rd, "dx": dx, "verdict": status, "instants": when, "last_output": end}
                col = []
                for stage in STAGES:
                    png = os.path.join(tmp, f"{name}-{stage}.png")
                    r = subprocess.run([a.boomsph, "picture", rd, "--time", f"{when[stage]:.6g}", "--view", VIEW,
                                        "--width", str(a.width), "-o", png], capture_output=True, text=True)
                    if r.returncode != 0:
                        fail(f"boomsph picture {rd} --time {when[stage]:.6g}: exit {r.returncode}: {r.stderr.strip()}")
                    # the snapshot drawn: the first at or after the instant ("... at t = T s -> FILE")
                    drawn = when[stage]
                    if " at t = " in r.stdout:
                        try:
                            drawn = float(r.stdout.split(" at t = ")[1].split(" s")[0])
                        except ValueError:
                            pass
                    when[stage] = drawn
                    col.append((stage, drawn, mpimg.imread(png)))
                panels.append((name, dx, status, col))
            h, w = panels[0][3][0][2].shape[:2]
            dpi = 100
            fig_w = 2 * w / dpi
            fig_h = 3 * (h / dpi + 0.3) + 0.2
            f, axes = plt.subplots(3, 2, figsize=(fig_w, fig_h), dpi=dpi)
            for c, (name, dx, status, col) in enumerate(panels):
                for r, (stage, tt, im) in enumerate(col):
                    ax = axes[r][c]
                    ax.imshow(im, interpolation="antialiased")
                    ax.set_axis_off()
                    ax.set_title(f"{name} (dx = {dx} m): {stage}, t = {tt:.1f} s", fontsize=9)
            f.subplots_adjust(left=0.005, right=0.995, top=1 - 0.25 / fig_h, bottom=0.005, hspace=0.25 / (h / dpi),
                              wspace=0.01)
            path = os.path.join(a.out, f"{a.prefix}-{fig}.png")
            f.savefig(path, dpi=dpi)
            plt.close(f)
            print(f"{path}: {', '.join(n for n in names)}")
    path = os.path.join(a.out, f"{a.prefix}-figures.json")
    record = merged_record(path, record) if a.only else record
    with open(path + ".tmp", "w") as f:
        json.dump(record, f, indent=1, sort_keys=True)
        f.write("\n")
    os.replace(path + ".tmp", path)


if __name__ == "__main__":
    main()
