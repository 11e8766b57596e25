#!/usr/bin/python3
"""Plots of a boomsph run's time series (RUN_DIR/timeseries.csv) as PNG files in RUN_DIR/plots/.

    /usr/bin/python3 scripts/plot_timeseries.py RUN_DIR [--threshold 0.05]

Writes, as the columns allow:
  plots/oil.png     escaped oil fraction (with the failure threshold and time) and oil volumes
  plots/boom.png    boom heave, heave velocity and the fluid force on the boom
  plots/gauges.png  one panel per gauge column (the columns between t and step)
  plots/run.png     kinetic energy and time step
and plots/index.json listing them ([{"file": ..., "title": ...}]). Each file is written to a
temporary name and renamed. Exit status: 0 done, 2 bad input, 3 numpy/matplotlib missing.
"""
import argparse
import csv
import json
import math
import os
import shutil
import sys
import tempfile

KNOWN = {"t", "step", "dt", "kinetic_energy", "fluid_particles", "oil_released", "oil_not_released",
         "oil_contained", "oil_escaped", "oil_escaped_fraction", "oil_mass_error", "boom_x", "boom_y",
         "boom_vy", "boom_fx", "boom_fy", "slick_head_thickness", "slick_head_x", "slick_length",
         "slick_face_thickness", "oil_below_tip", "slick_head_resolved"}


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    if not rows or not rows[0] or rows[0][0].strip() != "t":
        raise ValueError(f"{path}: the header row must start with the column t")
    header = [h.strip() for h in rows[0]]
    cols = {h: [] for h in header}
    for r in rows[1:]:
        if not r:
            continue
        for h, v in zip(header, r + [""] * (len(header) - len(r))):
            try:
                cols[h].append(float(v))
            except ValueError:
                cols[h].append(math.nan)
    return header, cols


def gauge_units(run_dir):
    """Units of the gauges from case.toml (pressure: Pa, elevation and front: m)."""
    units = {}
    try:
        import tomllib
        with open(os.path.join(run_dir, "case.toml"), "rb") as f:
            case = tomllib.load(f)
        for g in case.get("gauges", []):
            kind = g.get("type", "pressure")
            units[g.get("name", "")] = {"pressure": "Pa", "elevation": "m", "front": "m"}.get(kind, "")
    except Exception:  # noqa: BLE001 - units are a nicety
        pass
    return units


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run_dir")
    ap.add_argument("--threshold", type=float, default=0.05, help="failure threshold (escaped fraction)")
    a = ap.parse_args()

    own_cfg = None
    if not os.environ.get("MPLCONFIGDIR"):
        # matplotlib wants a writable config folder; a temporary one, removed at the end
        own_cfg = tempfile.mkdtemp(prefix="boomsph-mpl-")
        os.environ["MPLCONFIGDIR"] = own_cfg
    try:
        return plot(a)
    finally:
        if own_cfg:
            shutil.rmtree(own_cfg, ignore_errors=True)


def plot(a):
    try:
        import numpy as np
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        plt.rcParams["axes.formatter.useoffset"] = False
    except Exception as e:  # noqa: BLE001
        print(f"numpy or matplotlib cannot be imported by {sys.executable}: {e}", file=sys.stderr)
        return 3

    run = a.run_dir
    csv_path = os.path.join(run, "timeseries.csv")
    try:
        header, cols = read_csv(csv_path)
    except (OSError, ValueError) as e:
        print(f"cannot read {csv_path}: {e}", file=sys.stderr)
        return 2
    summary = {}
    try:
        with open(os.path.join(run, "summary.json")) as f:
            summary = json.load(f)
    except (OSError, ValueError):
        pass
    name = summary.get("case") or os.path.basename(os.path.abspath(run))
    out_dir = os.path.join(run, "plots")
    os.makedirs(out_dir, exist_ok=True)
    t = np.asarray(cols["t"], dtype=float)
    col = lambda k: np.asarray(cols[k], dtype=float)  # noqa: E731
    made = []

    def save(fig, fname, title):
        final = os.path.join(out_dir, fname)
        tmp = final + ".tmp"
        fig.savefig(tmp, format="png", dpi=110)
        plt.close(fig)
        os.replace(tmp, final)
        made.append({"file": "plots/" + fname, "title": title})

    def vline_failure(ax):
        ft = summary.get("failure_time")
        if isinstance(ft, (int, float)):
            ax.axvline(ft, color="#b2182b", ls=":", lw=1.2, label=f"failure, t = {ft:.1f} s")
        te = summary.get("transient_end")
        if isinstance(te, (int, float)):
            ax.axvspan(t.min() if t.size else 0, te, color="#999999", alpha=0.12, label="initial transient")

    # oil
    if "oil_escaped_fraction" in cols:
        fig, axs = plt.subplots(2, 1, figsize=(9, 6.2), sharex=True)
        ax = axs[0]
        ax.plot(t, 100 * col("oil_escaped_fraction"), color="#d55e00", lw=1.8, label="escaped")
        ax.axhline(100 * a.threshold, color="k", ls="--", lw=1, label=f"threshold {100 * a.threshold:g} %")
        vline_failure(ax)
        ax.set_ylabel("escaped oil (% of released)")
        ax.set_title(f"{name}: oil escaped past the boom")
        ax.legend(loc="best", fontsize=9)
        ax.grid(alpha=0.3)
        ax = axs[1]
        for k, c, lab in (("oil_released", "#0072b2", "released"), ("oil_contained", "#009e73", "contained"),
                          ("oil_escaped", "#d55e00", "escaped"), ("oil_not_released", "#999999", "not yet released")):
            if k in cols:
                ax.plot(t, col(k), color=c, lw=1.5, label=lab)
        ax.set_ylabel("oil volume (m² per m)")
        ax.set_xlabel("t (s)")
        ax.legend(loc="best", fontsize=9)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        save(fig, "oil.png", "Escaped oil fraction and oil volumes")

    # the slick's thickness from the oil's fields (docs/model.md §4.7)
    if "slick_head_thickness" in cols:
        fig, axs = plt.subplots(2, 1, figsize=(9, 5.6), sharex=True)
        ax = axs[0]
        head = col("slick_head_thickness")
        ax.plot(t, head, color="#0072b2", lw=1.6, label="headwave")
        ax.plot(t, col("slick_face_thickness"), color="#d55e00", lw=1.4, label="at the boom's face")
        unres = col("slick_head_resolved") < 0.5
        if unres.any():
            ax.plot(t[unres], head[unres], "o", ms=3, color="#999999", label="headwave thinner than 2h (unresolved)")
        h = summary.get("h")
        if isinstance(h, (int, float)):
            ax.axhline(2 * h, color="k", ls=":", lw=1, label=f"2h = {2 * h:.3g} m")
        ax.set_ylabel("oil thickness (m)")
        ax.set_title(f"{name}: the slick's thickness")
        ax.legend(loc="best", fontsize=9)
        ax.grid(alpha=0.3)
        ax = axs[1]
        ax.plot(t, col("slick_length"), color="#009e73", lw=1.5, label="slick length, nose to face (m)")
        ax.plot(t, col("oil_below_tip"), color="#cc79a7", lw=1.5, label="oil below the skirt tip (m² per m)")
        ax.set_xlabel("t (s)")
        ax.legend(loc="best", fontsize=9)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        save(fig, "thickness.png", "The slick's headwave and face thickness, length and oil below the skirt tip")

    # boom
    if "boom_y" in cols:
        panels = [(k, lab) for k, lab in (("boom_y", "heave: y of the centre (m)"), ("boom_vy", "heave velocity (m/s)"))
                  if k in cols]
        force = [k for k in ("boom_fx", "boom_fy") if k in cols]
        n = len(panels) + (1 if force else 0)
        fig, axs = plt.subplots(n, 1, figsize=(9, 2.3 * n + 0.8), sharex=True, squeeze=False)
        axs = axs[:, 0]
        for ax, (k, lab) in zip(axs, panels):
            ax.plot(t, col(k), color="#0072b2", lw=1.5)
            ax.set_ylabel(lab)
            ax.grid(alpha=0.3)
        if force:
            ax = axs[-1]
            for k, c in zip(force, ("#e69f00", "#cc79a7")):
                ax.plot(t, col(k), color=c, lw=1.5, label=("F_x" if k == "boom_fx" else "F_y"))
            ax.set_ylabel("fluid force (N per m)")
            ax.legend(loc="best", fontsize=9)
            ax.grid(alpha=0.3)
        axs[0].set_title(f"{name}: boom heave and force")
        axs[-1].set_xlabel("t (s)")
        fig.tight_layout()
        save(fig, "boom.png", "Boom heave, heave velocity and force")

    # gauges: the columns between t and step (or any column boomsph does not write itself)
    if "step" in header:
        gauges = header[1:header.index("step")]
    else:
        gauges = [h for h in header[1:] if h not in KNOWN]
    if gauges:
        units = gauge_units(run)
        for part in range(0, len(gauges), 6):
            group = gauges[part:part + 6]
            fig, axs = plt.subplots(len(group), 1, figsize=(9, 1.9 * len(group) + 0.9), sharex=True, squeeze=False)
            axs = axs[:, 0]
            for ax, g in zip(axs, group):
                ax.plot(t, col(g), color="#0072b2", lw=1.5)
                u = units.get(g, "")
                ax.set_ylabel(f"{g} ({u})" if u else g)
                ax.grid(alpha=0.3)
            axs[0].set_title(f"{name}: gauges")
            axs[-1].set_xlabel("t (s)")
            fig.tight_layout()
            fname = "gauges.png" if part == 0 else f"gauges_{part // 6 + 1}.png"
            save(fig, fname, "Gauges: " + ", ".join(group))

    # run health
    if "kinetic_energy" in cols or "dt" in cols:
        fig, axs = plt.subplots(2, 1, figsize=(9, 5), sharex=True)
        if "kinetic_energy" in cols:
            axs[0].plot(t, col("kinetic_energy"), color="#009e73", lw=1.5)
        axs[0].set_ylabel("kinetic energy (J per m)")
        axs[0].set_title(f"{name}: kinetic energy and time step")
        axs[0].grid(alpha=0.3)
        if "dt" in cols:
            dt = col("dt")
            ok = dt > 0
            axs[1].plot(t[ok], dt[ok], color="#56b4e9", lw=1.5)
            if ok.any():
                axs[1].set_yscale("log")
        axs[1].set_ylabel("time step (s)")
        axs[1].set_xlabel("t (s)")
        axs[1].grid(alpha=0.3)
        fig.tight_layout()
        save(fig, "run.png", "Kinetic energy and time step")

    idx = os.path.join(out_dir, "index.json")
    with open(idx + ".tmp", "w") as f:
        json.dump(made, f, indent=1)
        f.write("\n")
    os.replace(idx + ".tmp", idx)
    return 0


if __name__ == "__main__":
    sys.exit(main())
