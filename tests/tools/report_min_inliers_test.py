#!/usr/bin/python3
"""scenarios/report.py draws the localization-failure line of the inliers plot at the scenario's
localization_min_inliers (read from the run folder's scenario.yaml, a sweep run's
runs/<id>/scenario.yaml), and at 6 when the scenario does not say.

Run with Debian's python3 and python3-matplotlib, as `vtrbench report` runs report.py:
  /usr/bin/python3 tests/tools/report_min_inliers_test.py [path/to/report.py]
Builds tiny fake results folders in a temporary folder, runs report.py's build() on each and reads
the red dashed horizontal lines off the inliers figures before they are saved. Exit 0 when every
check passes, 1 otherwise.
"""

import importlib.util
import json
import os
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = (sys.argv[1] if len(sys.argv) > 1 else
          os.path.join(HERE, "..", "..", "scenarios", "report.py"))

spec = importlib.util.spec_from_file_location("report", SCRIPT)
report = importlib.util.module_from_spec(spec)
spec.loader.exec_module(report)

failures = []


def check(condition, what):
    print("%s: %s" % ("ok" if condition else "FAIL", what))
    if not condition:
        failures.append(what)


def write(path, text):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, "w") as f:
        f.write(text)


def summary(name):
    repeat = {"datetime": "2021-08-03T03:00", "features": "orb", "autonomous": True,
              "distance_m": 12.0, "rmse_m": 0.05, "max_error_m": 0.1,
              "localization_failures": 1, "localization_attempts": 10,
              "inliers": {"min": 4, "q1": 15, "median": 30, "q3": 45, "max": 80}}
    return {"scenario": name, "repeats": [repeat]}


def fake_run(folder, min_inliers):
    """A run folder: summary.json, scenario.yaml (with the minimum unless None), frames.csv."""
    write(os.path.join(folder, "summary.json"), json.dumps(summary("fake")))
    yaml = "name: fake\nworld: proving_ground\nfeatures: orb\n"
    if min_inliers is not None:
        yaml += "localization_min_inliers: %d\n" % min_inliers
    write(os.path.join(folder, "scenario.yaml"), yaml + "camera_rate_hz: 5\n")
    write(os.path.join(folder, "repeat_0", "frames.csv"),
          "distance_along_m,lateral_true_m\n0,0.01\n1,0.02\n2,-0.01\n")


def failure_lines(results, work):
    """{figure name: sorted y of the red dashed horizontal lines} of build()'s inliers figures,
    and the HTML."""
    found = {}
    save = report.save_figure

    def capture(fig, figures, name, saved):
        if name.startswith("inliers_"):
            ys = []
            for line in fig.axes[0].get_lines():
                y = list(line.get_ydata())
                if line.get_linestyle() == "--" and len(y) == 2 and y[0] == y[1]:
                    ys.append(float(y[0]))
            found[name] = sorted(ys)
        return save(fig, figures, name, saved)

    report.save_figure = capture
    try:
        html_path = os.path.join(work, "report.html")
        report.build(results, html_path, os.path.join(work, "figures"))
    finally:
        report.save_figure = save
    with open(html_path) as f:
        return found, f.read()


with tempfile.TemporaryDirectory() as tmp:
    # A run with localization_min_inliers: 20.
    run = os.path.join(tmp, "run20")
    fake_run(run, 20)
    lines, page = failure_lines(run, os.path.join(tmp, "out20"))
    check(lines == {"inliers_0.png": [20.0]},
          "a run with localization_min_inliers: 20 has its failure line at 20 (lines %s)" % lines)
    check("<span id='min-inliers'>20</span>" in page, "the HTML names the line's 20 inliers")

    # A run whose scenario.yaml leaves it out, and one without scenario.yaml: 6.
    run = os.path.join(tmp, "run_default")
    fake_run(run, None)
    lines, _ = failure_lines(run, os.path.join(tmp, "out_default"))
    check(lines == {"inliers_0.png": [6.0]}, "no localization_min_inliers: the line at 6 (%s)" % lines)
    os.remove(os.path.join(run, "scenario.yaml"))
    lines, _ = failure_lines(run, os.path.join(tmp, "out_none"))
    check(lines == {"inliers_0.png": [6.0]}, "no scenario.yaml: the line at 6 (%s)" % lines)

    # A sweep over localization_min_inliers: each setting's figure has its own run's line.
    sweep = os.path.join(tmp, "sweep")
    runs = []
    for run_id, minimum in (("r6", 6), ("r25", 25)):
        fake_run(os.path.join(sweep, "runs", run_id), minimum)
        runs.append({"id": run_id, "params": {"localization_min_inliers": minimum},
                     "summary": summary(run_id)})
    write(os.path.join(sweep, "sweep.json"),
          json.dumps({"name": "fake_sweep", "complete": True,
                      "grid_keys": ["localization_min_inliers"], "runs": runs}))
    lines, page = failure_lines(sweep, os.path.join(tmp, "out_sweep"))
    check(sorted(lines.values()) == [[6.0], [25.0]],
          "a sweep's settings 6 and 25 have their lines at 6 and 25 (%s)" % lines)
    check("<span id='min-inliers'>6 or 25</span>" in page, "the sweep's HTML names both")

    # A value that is not a number is bad input, exit code 2.
    run = os.path.join(tmp, "run_bad")
    fake_run(run, None)
    write(os.path.join(run, "scenario.yaml"), "localization_min_inliers: many\n")
    code = report.main(["report.py", run, os.path.join(tmp, "bad.html"), os.path.join(tmp, "f")])
    check(code == 2, "localization_min_inliers: many is bad input (exit %d)" % code)

# The script travels inside the binary as a C++ raw string (scenarios/report_script.h.in).
with open(SCRIPT) as f:
    check(')vtrb_report_py"' not in f.read(), "report.py does not end the raw string it is put in")

print("%d failed" % len(failures) if failures else "all passed")
sys.exit(1 if failures else 0)
