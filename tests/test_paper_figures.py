#!/usr/bin/python3
"""scripts/paper_figures.py's choice of runs and instants, on designed run folders (no boomsph):
the run is taken from the first --runs folder where it finished, else from the first that holds
its snapshots; the instants are the end of the pour (not before inlet.duration), the first output
after it with oil at the boom's face, and 1.5 s after the failure (the run's end when it held,
and at most the run's end).

    /usr/bin/python3 tests/test_paper_figures.py SCRIPTS_DIR
"""
import importlib.util
import json
import os
import sys
import tempfile

spec = importlib.util.spec_from_file_location("paper_figures", os.path.join(sys.argv[1], "paper_figures.py"))
pf = importlib.util.module_from_spec(spec)
spec.loader.exec_module(pf)

failures = []


def check(what, got, want):
    if isinstance(want, float):
        ok = got is not None and abs(got - want) < 1e-9
    else:
        ok = got == want
    if not ok:
        failures.append(f"{what}: got {got!r}, want {want!r}")


def run_folder(root, name, summary, rows, duration=2.0, snapshots=True):
    d = os.path.join(root, name)
    os.makedirs(d)
    with open(os.path.join(d, "case.toml"), "w") as f:
        f.write(f"[inlet]\nphase = \"oil\"\nduration = {duration}\n")
    if snapshots:
        open(os.path.join(d, "snapshots.pvd"), "w").write("<VTKFile/>\n")
    if summary is not None:
        json.dump(summary, open(os.path.join(d, "summary.json"), "w"))
    with open(os.path.join(d, "timeseries.csv"), "w") as f:
        f.write("t,oil_released,oil_not_released,slick_face_thickness\n")
        for r in rows:
            f.write(",".join(str(v) for v in r) + "\n")
    return d


with tempfile.TemporaryDirectory() as tmp:
    fine, coarse = os.path.join(tmp, "fine"), os.path.join(tmp, "coarse")
    # the pour ends at 2.0 s, the oil reaches the face at 6.0 s, the boom fails at 7.0 s; the run ends at 12 s
    rows = [(0.1 * k, min(0.4, 0.02 * k), max(0.0, 0.4 - 0.02 * k), 0.05 if k >= 60 else "nan") for k in range(121)]
    failed = {"status": "finished", "verdict": "failed", "failed": True, "failure_time": 7.0, "dx": 0.047}
    a = run_folder(fine, "fig4-light", failed, rows)
    when, end = pf.instants(a, failed)
    check("poured", when["poured"], 2.0)
    check("meeting", when["meeting"], 6.0)
    check("outcome", when["outcome"], 8.5)
    check("end", end, 12.0)
    # held: the outcome is the run's end; a failure 1 s before the end: the outcome is the end
    held = {"status": "finished", "verdict": "held", "failed": False, "failure_time": None}
    b = run_folder(fine, "fig5-u03", held, rows)
    check("held outcome", pf.instants(b, held)[0]["outcome"], 12.0)
    late = dict(failed, failure_time=11.0)
    c = run_folder(fine, "fig7-calm", late, rows)
    check("late outcome", pf.instants(c, late)[0]["outcome"], 12.0)
    # a coarse inlet releases its one row at once: the pour still lasts inlet.duration (2 s)
    quick = [(0.1 * k, 0.4 if k else 0.0, 0.0, 0.05 if k >= 60 else "nan") for k in range(121)]
    d = run_folder(coarse, "fig4-heavy", failed, quick)
    check("coarse poured", pf.instants(d, failed)[0]["poured"], 2.0)
    # no oil at the face: meeting half-way from the pour to the end
    dry = [(0.1 * k, min(0.4, 0.02 * k), max(0.0, 0.4 - 0.02 * k), "nan") for k in range(121)]
    e = run_folder(fine, "fig6-minus30", held, dry)
    check("dry meeting", pf.instants(e, held)[0]["meeting"], 7.0)
    # the run: finished in the fine folder wins; an unstable one (no summary) gives way to a finished coarse one
    run_folder(coarse, "fig4-light", failed, rows)
    check("pick finished fine", pf.pick_run([fine, coarse], "fig4-light")[0], a)
    run_folder(fine, "fig7-waves", None, rows)
    cw = run_folder(coarse, "fig7-waves", failed, rows)
    check("pick finished coarse", pf.pick_run([fine, coarse], "fig7-waves")[0], cw)
    # nothing finished: the first folder that holds snapshots
    run_folder(fine, "fig5-u07", None, rows, snapshots=False)
    uw = run_folder(coarse, "fig5-u07", None, rows)
    check("pick unfinished with snapshots", pf.pick_run([fine, coarse], "fig5-u07")[0], uw)
    # --only redraws some figures: their runs' records replace the old ones, the others stay
    rec = os.path.join(tmp, "literal-figures.json")
    json.dump({"fig4-light": {"dx": 0.047}, "fig7-waves": {"dx": 0.094}}, open(rec, "w"))
    m = pf.merged_record(rec, {"fig7-waves": {"dx": 0.047}, "fig7-calm": {"dx": 0.047}})
    check("merged record", m, {"fig4-light": {"dx": 0.047}, "fig7-waves": {"dx": 0.047}, "fig7-calm": {"dx": 0.047}})
    check("merged into nothing", pf.merged_record(os.path.join(tmp, "none.json"), {"a": 1}), {"a": 1})

if failures:
    print("\n".join(failures))
    sys.exit(1)
print("test_paper_figures: every check passed")
