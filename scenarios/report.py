"""vtrbench report: a self-contained HTML report of a run, a sweep or a comparison.

Run by `vtrbench report` (which carries this script inside the binary) with Debian's python3 and
python3-matplotlib: report.py RESULTS_DIR HTML_FILE FIGURES_DIR. Reads summary.json (a run),
sweep.json (a sweep: every run's parameters and summary) and compare.json (an offline comparison),
the per-repeat frames.csv, trajectory_true.tum and left_N.png, and the run's teach_path.csv. Writes
the plots as PNG files into FIGURES_DIR and one HTML file with everything embedded (no network
references). Every file is written to a temporary name and renamed. Bad input: one line
"error: ..." and exit code 2.
"""

import base64
import csv
import html
import io
import json
import math
import os
import sys
import textwrap

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib import colormaps  # noqa: E402

MIN_INLIERS = 6  # fewer RANSAC inliers = a localization failure, unless the scenario sets another
MAX_GROUP_FIGURES = 4  # per-setting figures beyond this many settings are left out
DAY_COLOURS = ["#008080", "#6495ed", "#d2691e", "#8b008b", "#556b2f"]


class InputProblem(Exception):
    """Bad or missing input: reported as one line and exit code 2."""


# ------------------------------------------------------------------------------------------------
# Files


def write_atomically(path, data):
    """Writes bytes or text to a temporary name beside `path`, then renames it."""
    tmp = "%s.tmp.%d" % (path, os.getpid())
    with open(tmp, "wb") as out:
        out.write(data.encode() if isinstance(data, str) else data)
    os.replace(tmp, path)


def load_json(path):
    try:
        with open(path) as f:
            return json.load(f)
    except OSError as e:
        raise InputProblem("%s: cannot open (%s)" % (path, e.strerror))
    except json.JSONDecodeError as e:
        raise InputProblem("%s:%d:%d: not valid JSON: %s" % (path, e.lineno, e.colno, e.msg))


def read_frames(path):
    """frames.csv of a repeat as a dict of float columns (empty when missing)."""
    if not os.path.exists(path):
        return {}
    columns = {}
    with open(path) as f:
        for row in csv.DictReader(f):
            for key, value in row.items():
                columns.setdefault(key, []).append(float(value))
    return columns


def min_inliers_of(run_dir):
    """The run's localization_min_inliers: from the effective scenario.yaml that vtrbench writes
    into a run's folder, else from a sweep run's run.yaml; MIN_INLIERS when neither sets it."""
    for name in ("scenario.yaml", "run.yaml"):
        path = os.path.join(run_dir, name)
        if not os.path.exists(path):
            continue
        try:
            with open(path) as f:
                lines = f.read().splitlines()
        except (OSError, UnicodeDecodeError) as e:
            raise InputProblem("%s: cannot read (%s)" % (path, e))
        for number, line in enumerate(lines, 1):
            if line.startswith("localization_min_inliers:"):
                value = line.split(":", 1)[1].split("#", 1)[0].strip()
                try:
                    return int(value)
                except ValueError:
                    raise InputProblem("%s:%d: localization_min_inliers: not an integer: %r"
                                       % (path, number, value))
        if name == "scenario.yaml":
            break  # the effective scenario leaves it out only where it is the default
    return MIN_INLIERS


def read_xy_csv(path):
    xs, ys = [], []
    if os.path.exists(path):
        with open(path) as f:
            for row in csv.DictReader(f):
                xs.append(float(row["x_m"]))
                ys.append(float(row["y_m"]))
    return xs, ys


def read_tum_xy(path):
    xs, ys = [], []
    if os.path.exists(path):
        with open(path) as f:
            for line in f:
                parts = line.split()
                if len(parts) >= 3:
                    xs.append(float(parts[1]))
                    ys.append(float(parts[2]))
    return xs, ys


# ------------------------------------------------------------------------------------------------
# Results as runs and repeats


def load_results(results):
    """(kind, title, runs, grid_keys, compare): runs = [{id, dir, params, summary}]."""
    compare = None
    for candidate in ("compare.json", os.path.join("compare", "compare.json")):
        if os.path.exists(os.path.join(results, candidate)):
            compare = load_json(os.path.join(results, candidate))
            break
    if os.path.exists(os.path.join(results, "sweep.json")):
        sweep = load_json(os.path.join(results, "sweep.json"))
        runs = []
        for run in sweep.get("runs", []):
            if run.get("summary") is None:
                continue
            run_dir = os.path.join(results, "runs", run["id"])
            runs.append({"id": run["id"], "dir": run_dir, "params": run.get("params", {}),
                         "summary": run["summary"], "min_inliers": min_inliers_of(run_dir)})
        title = "Sweep %s" % sweep.get("name", "?")
        if not sweep.get("complete", True):
            title += " (incomplete: %d runs missing)" % len(sweep.get("missing", []))
        return "sweep", title, runs, sweep.get("grid_keys", []), compare
    if os.path.exists(os.path.join(results, "summary.json")):
        summary = load_json(os.path.join(results, "summary.json"))
        run = {"id": summary.get("scenario", "run"), "dir": results, "params": {},
               "summary": summary, "min_inliers": min_inliers_of(results)}
        return "run", "Run %s" % summary.get("scenario", "?"), [run], [], compare
    if compare is not None:
        return "compare", "Comparison %s" % compare.get("scene", "?"), [], [], compare
    raise InputProblem("%s: holds no summary.json, sweep.json or compare.json" % results)


def setting_of(params, keys=None):
    """The parameters apart from the repeat time, as a sorted tuple (a group of runs)."""
    return tuple(sorted((k, json.dumps(v)) for k, v in params.items()
                        if k != "repeat" and (keys is None or k in keys)))


def setting_label(setting):
    return ", ".join("%s=%s" % (k, json.loads(v)) for k, v in setting) or "all runs"


def repeats_of(runs):
    """Every repeat of every run: dicts with the run, its index and the summary's fields."""
    out = []
    for run in runs:
        for index, repeat in enumerate(run["summary"].get("repeats", [])):
            record = dict(repeat)
            record["run"] = run
            record["dir"] = os.path.join(run["dir"], "repeat_%d" % index)
            record["setting"] = setting_of(run["params"])
            record["min_inliers"] = run["min_inliers"]
            out.append(record)
    return out


def time_of_day(repeat):
    return repeat.get("datetime", "0000-00-00T00:00")[11:16]


def date_of(repeat):
    return repeat.get("datetime", "0000-00-00")[:10]


def min_inliers_in(group):
    """The failure thresholds of a group's repeats, smallest first (one value unless the runs of a
    setting were made with different scenarios)."""
    return sorted({r.get("min_inliers", MIN_INLIERS) for r in group}) or [MIN_INLIERS]


def by_setting(repeats):
    groups = {}
    for r in repeats:
        groups.setdefault(r["setting"], []).append(r)
    for group in groups.values():
        group.sort(key=lambda r: (time_of_day(r), date_of(r)))
    return groups


# ------------------------------------------------------------------------------------------------
# Figures


def save_figure(fig, figures, name, saved):
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=110, bbox_inches="tight")
    plt.close(fig)
    data = buffer.getvalue()
    write_atomically(os.path.join(figures, name), data)
    saved.append(name)
    return data


def wrapped(title, width_in):
    """A title broken into lines that fit an axes about width_in inches wide (10 pt type): a
    sweep's setting names every grid value and would otherwise widen the figure to fit it."""
    return textwrap.fill(title, max(40, int(width_in * 13)))


def inliers_box_plot(group, title):
    """Inliers per repeat time (min, quartiles, max), coloured by date, with a line at the run's
    localization_min_inliers (fewer is a failure)."""
    dates = sorted({date_of(r) for r in group})
    colour = {d: DAY_COLOURS[i % len(DAY_COLOURS)] for i, d in enumerate(dates)}
    stats = []
    for r in group:
        q = r.get("inliers", {})
        stats.append({"label": time_of_day(r), "whislo": q.get("min", 0), "q1": q.get("q1", 0),
                      "med": q.get("median", 0), "q3": q.get("q3", 0),
                      "whishi": q.get("max", 0), "fliers": []})
    fig, ax = plt.subplots(figsize=(max(6.0, 0.32 * len(stats) + 2.0), 3.4))
    boxes = ax.bxp(stats, patch_artist=True, showfliers=False,
                   medianprops={"color": "black", "linewidth": 1.5})
    for patch, r in zip(boxes["boxes"], group):
        patch.set_facecolor(colour[date_of(r)])
    for minimum in min_inliers_in(group):
        ax.axhline(minimum, color="red", linestyle="--", linewidth=1.2,
                   label="%d inliers (failure below)" % minimum)
    for d in dates:
        ax.plot([], [], color=colour[d], linewidth=6, label="repeat on %s" % d)
    ax.set_xlabel("Repeat time (hh:mm)")
    ax.set_ylabel("Number of inliers")
    ax.set_title(wrapped(title, 0.32 * len(stats) + 2.0), fontsize=10)
    ax.tick_params(axis="x", rotation=-70)
    ax.legend(loc="upper right", fontsize=8)
    ax.grid(axis="y", alpha=0.3)
    return fig


def error_figure(group, title):
    """Ground-truth lateral error along the path per repeat, and RMSE per repeat."""
    fig, (ax, bars) = plt.subplots(1, 2, figsize=(11, 3.4), gridspec_kw={"width_ratios": [3, 2]})
    cmap = colormaps["viridis"]
    for r in group:
        frames = read_frames(os.path.join(r["dir"], "frames.csv"))
        if not frames:
            continue
        minutes = int(time_of_day(r)[:2]) * 60 + int(time_of_day(r)[3:])
        ax.plot(frames["distance_along_m"], frames["lateral_true_m"], linewidth=1,
                color=cmap(0.9 * minutes / 1440.0), label=r.get("label", time_of_day(r)))
    ax.set_xlabel("Distance along the taught path (m, estimated)")
    ax.set_ylabel("Lateral error (m, ground truth)")
    ax.set_title(wrapped("Path-tracking error: " + title, 6.6), fontsize=10)
    ax.grid(alpha=0.3)
    if len(group) <= 12:
        ax.legend(fontsize=7, ncol=2)
    labels = [time_of_day(r) for r in group]
    colours = ["#2e8b57" if r.get("autonomous") else "#cd3333" for r in group]
    bars.bar(range(len(group)), [r.get("rmse_m", 0.0) for r in group], color=colours)
    bars.set_xticks(range(len(group)), labels, rotation=-70, fontsize=8)
    bars.set_ylabel("RMSE (m)")
    bars.set_title("RMSE per repeat (green: autonomous, red: not)", fontsize=10)
    bars.grid(axis="y", alpha=0.3)
    return fig


def map_figure(runs, repeats, title):
    """Top-down map: the ground-truth taught path and each repeat's ground-truth trajectory."""
    fig, ax = plt.subplots(figsize=(6.5, 6.0))
    taught = read_xy_csv(os.path.join(runs[0]["dir"], "teach_path.csv"))
    cmap = colormaps["viridis"]
    for r in repeats[:60]:
        xs, ys = read_tum_xy(os.path.join(r["dir"], "trajectory_true.tum"))
        if xs:
            minutes = int(time_of_day(r)[:2]) * 60 + int(time_of_day(r)[3:])
            ax.plot(xs, ys, linewidth=0.8, color=cmap(0.9 * minutes / 1440.0), alpha=0.8)
    if taught[0]:
        ax.plot(taught[0], taught[1], color="black", linewidth=2.2, linestyle="--",
                label="taught path")
        ax.plot(taught[0][0], taught[1][0], "go", markersize=8, label="start")
    ax.plot([], [], color=cmap(0.5), label="repeats (colour: time of day)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x east (m)")
    ax.set_ylabel("y north (m)")
    ax.set_title(wrapped(title, 6.5), fontsize=10)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    return fig


def thumbnail(path, width=192):
    """A JPEG thumbnail of an image, as bytes (Pillow comes with matplotlib)."""
    from PIL import Image

    with Image.open(path) as image:
        image = image.convert("RGB")
        height = int(round(image.height * width / image.width))
        image = image.resize((width, height))
        buffer = io.BytesIO()
        image.save(buffer, format="JPEG", quality=82)
        return buffer.getvalue()


def repeat_images(r):
    if not os.path.isdir(r["dir"]):
        return []
    names = [n for n in os.listdir(r["dir"]) if n.startswith("left_") and n.endswith(".png")]
    names.sort(key=lambda n: int(n[5:-4]) if n[5:-4].isdigit() else 0)
    return [os.path.join(r["dir"], n) for n in names]


def conditions_figure(group):
    """One image per repeat time (the middle one), labelled, like the paper's conditions figure."""
    chosen = [(r, repeat_images(r)) for r in group]
    chosen = [(r, images[len(images) // 2]) for r, images in chosen if images]
    if not chosen:
        return None
    columns = min(8, len(chosen))
    rows = int(math.ceil(len(chosen) / columns))
    fig, axes = plt.subplots(rows, columns, figsize=(2.0 * columns, 1.55 * rows), squeeze=False)
    for ax in axes.flat:
        ax.axis("off")
    for ax, (r, image) in zip(axes.flat, chosen):
        ax.imshow(plt.imread(image))
        ax.text(0.95, 0.06, time_of_day(r), transform=ax.transAxes, ha="right", va="bottom",
                color="white", fontsize=9, family="monospace",
                bbox={"facecolor": "black", "alpha": 0.6, "pad": 1.5, "edgecolor": "none"})
    fig.subplots_adjust(wspace=0.03, hspace=0.03)
    return fig


# ------------------------------------------------------------------------------------------------
# Tables


def failure_table(repeats):
    """The paper's Table II per localization feature type."""
    rows = {}
    for r in repeats:
        row = rows.setdefault(r.get("features", "?"), {"distance": 0.0, "repeats": 0,
                                                       "with_failures": 0, "failures": 0,
                                                       "vo": 0.0, "vo_max": 0.0,
                                                       "autonomous": 0, "attempts": 0})
        row["distance"] += r.get("distance_m", 0.0)
        row["repeats"] += 1
        failures = r.get("localization_failures", 0)
        row["with_failures"] += 1 if failures > 0 else 0
        row["failures"] += failures
        row["attempts"] += r.get("localization_attempts", 0)
        row["vo"] += r.get("vo_distance_during_failures_m", 0.0)
        row["vo_max"] = max(row["vo_max"], r.get("vo_distance_during_failures_m", 0.0))
        row["autonomous"] += 1 if r.get("autonomous") else 0
    lines = ["<table id='failure-table'><tr><th>features</th><th>total distance</th>"
             "<th>repeats</th><th>autonomous</th><th>repeats with failures</th>"
             "<th>failures / attempts</th><th>distance on VO (sum, max of a repeat)</th></tr>"]
    for features, row in sorted(rows.items()):
        lines.append("<tr><td>%s</td><td>%.2f km</td><td>%d</td><td>%d</td><td>%d</td>"
                     "<td>%d / %d</td><td>%.1f m, %.1f m</td></tr>"
                     % (html.escape(features), row["distance"] / 1000.0, row["repeats"],
                        row["autonomous"], row["with_failures"], row["failures"],
                        row["attempts"], row["vo"], row["vo_max"]))
    lines.append("</table>")
    return "\n".join(lines)


def repeats_table(repeats):
    lines = ["<table class='small'><tr><th>setting</th><th>repeat</th><th>features</th>"
             "<th>autonomous</th><th>distance</th><th>RMSE</th><th>max error</th>"
             "<th>failures / attempts</th><th>wrong localizations (taken)</th>"
             "<th>median inliers</th><th>sim / wall</th></tr>"]
    for r in repeats:
        ok = r.get("autonomous")
        # Summaries written before the wrong localizations were counted have no such field.
        wrong = ("%d (%d)" % (r["wrong_localizations"], r.get("wrong_localizations_taken", 0))
                 if "wrong_localizations" in r else "-")
        lines.append("<tr><td>%s</td><td>%s</td><td>%s</td><td class='%s'>%s</td>"
                     "<td>%.1f m</td><td>%.3f m</td><td>%.3f m</td><td>%d / %d</td><td>%s</td>"
                     "<td>%g</td><td>%.0f / %.0f s</td></tr>"
                     % (html.escape(setting_label(r["setting"])), html.escape(r.get("datetime", "")),
                        html.escape(r.get("features", "")), "good" if ok else "bad",
                        "yes" if ok else "no", r.get("distance_m", 0), r.get("rmse_m", 0),
                        r.get("max_error_m", 0), r.get("localization_failures", 0),
                        r.get("localization_attempts", 0), wrong,
                        r.get("inliers", {}).get("median", 0), r.get("sim_s", 0),
                        r.get("wall_s", 0)))
    lines.append("</table>")
    return "\n".join(lines)


def colour_of(value):
    """A cell colour for a share in [0, 1]: red (0) through yellow to green (1)."""
    rgba = colormaps["RdYlGn"](max(0.0, min(1.0, value)))
    return "#%02x%02x%02x" % tuple(int(255 * c) for c in rgba[:3])


def compare_tables(compare):
    out = []
    for features, table in sorted(compare.get("features", {}).items()):
        teach = table.get("teach", [])
        repeat = table.get("repeat", [])
        out.append("<h3>%s</h3><table class='compare'><tr><th>teach \\ repeat</th>%s</tr>"
                   % (html.escape(features), "".join("<th>%s</th>" % html.escape(r) for r in repeat)))
        for t, label in enumerate(teach):
            cells = []
            for j in range(len(repeat)):
                median = table["median_inliers"][t][j]
                rate = table["success_rate"][t][j]
                cells.append("<td style='background:%s'>%g<br><span class='rate'>%.0f%%</span></td>"
                             % (colour_of(rate), median, 100.0 * rate))
            out.append("<tr><th>%s</th>%s</tr>" % (html.escape(label), "".join(cells)))
        out.append("</table>")
    return ("<p>Median inliers per teach x repeat condition; the cell colour and the percentage "
            "are the share of repeat keyframes with at least %d inliers.</p>" % MIN_INLIERS
            + "\n".join(out))


def tuning(runs, grid_keys, figures, saved):
    """Controller settings: mean RMSE and max error per setting, a plot, and the best setting."""
    keys = [k for k in grid_keys if k.startswith("controller.")]
    if not keys:
        return None, None
    settings = {}
    for run in runs:
        setting = setting_of(run["params"], keys)
        row = settings.setdefault(setting, {"repeats": 0, "autonomous": 0, "rmse": [],
                                            "max": 0.0, "params": {k: run["params"].get(k)
                                                                   for k in keys}})
        for r in run["summary"].get("repeats", []):
            row["repeats"] += 1
            row["autonomous"] += 1 if r.get("autonomous") else 0
            row["rmse"].append(r.get("rmse_m", 0.0))
            row["max"] = max(row["max"], r.get("max_error_m", 0.0))
    for row in settings.values():
        row["mean_rmse"] = sum(row["rmse"]) / max(1, len(row["rmse"]))
        row["all_autonomous"] = row["autonomous"] == row["repeats"] and row["repeats"] > 0
    best_key = min(settings, key=lambda s: (not settings[s]["all_autonomous"],
                                            -settings[s]["autonomous"],
                                            settings[s]["mean_rmse"]))
    best = settings[best_key]

    # Plot: RMSE and max error against the first controller field, one line per value of the rest.
    x_key = keys[0]
    fig, (ax_rmse, ax_max) = plt.subplots(1, 2, figsize=(11, 3.6))
    lines = {}
    for setting, row in settings.items():
        rest = tuple((k, v) for k, v in setting if k != x_key)
        lines.setdefault(rest, []).append((row["params"][x_key], row))
    for rest, points in sorted(lines.items()):
        points.sort(key=lambda p: p[0])
        label = setting_label(rest) if rest else "all"
        xs = [p[0] for p in points]
        ax_rmse.plot(xs, [p[1]["mean_rmse"] for p in points], "o-", label=label)
        ax_max.plot(xs, [p[1]["max"] for p in points], "o-", label=label)
        for p in points:
            if not p[1]["all_autonomous"]:
                ax_rmse.plot(p[0], p[1]["mean_rmse"], "rx", markersize=10)
    ax_rmse.plot(best["params"][x_key], best["mean_rmse"], "*", color="gold", markersize=16,
                 markeredgecolor="black", label="best")
    for ax, what in ((ax_rmse, "mean RMSE over repeats (m)"), (ax_max, "max error (m)")):
        ax.set_xlabel(x_key)
        ax.set_ylabel(what)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
    ax_rmse.set_title("Path-tracking RMSE (red x: not every repeat autonomous)", fontsize=10)
    ax_max.set_title("Largest lateral error", fontsize=10)
    png = save_figure(fig, figures, "tuning.png", saved)

    # Table, best first in bold.
    lines_html = ["<table id='tuning-table'><tr>%s<th>repeats</th><th>autonomous</th>"
                  "<th>mean RMSE</th><th>max error</th></tr>"
                  % "".join("<th>%s</th>" % html.escape(k) for k in keys)]
    for setting, row in sorted(settings.items(), key=lambda item: item[1]["mean_rmse"]):
        cls = " class='best'" if setting == best_key else ""
        lines_html.append("<tr%s>%s<td>%d</td><td class='%s'>%d</td><td>%.4f m</td>"
                          "<td>%.3f m</td></tr>"
                          % (cls, "".join("<td>%s</td>" % html.escape(str(row["params"][k]))
                                          for k in keys), row["repeats"],
                             "good" if row["all_autonomous"] else "bad", row["autonomous"],
                             row["mean_rmse"], row["max"]))
    lines_html.append("</table>")
    best_text = ("<p id='best-setting'><b>Best setting</b> (lowest mean RMSE among settings with "
                 "every repeat autonomous): %s, mean RMSE %.4f m, max error %.3f m, %d/%d "
                 "autonomous.</p>" % (html.escape(setting_label(best_key)), best["mean_rmse"],
                                      best["max"], best["autonomous"], best["repeats"]))
    tuning_json = {"keys": keys, "best": best["params"], "settings": [
        dict(row["params"], repeats=row["repeats"], autonomous=row["autonomous"],
             mean_rmse_m=row["mean_rmse"], max_error_m=row["max"]) for row in settings.values()]}
    return (best_text + img_tag(png, "tuning") + "\n".join(lines_html)), tuning_json


# ------------------------------------------------------------------------------------------------
# HTML


def img_tag(png, name, cls="figure"):
    return ("<img class='%s' alt='%s' src='data:image/png;base64,%s'>"
            % (cls, html.escape(name), base64.b64encode(png).decode()))


STYLE = """
body { font-family: DejaVu Sans, Helvetica, Arial, sans-serif; margin: 1.5em; color: #222; }
h1 { font-size: 1.5em; } h2 { border-bottom: 1px solid #ccc; margin-top: 1.6em; }
table { border-collapse: collapse; margin: 0.6em 0; font-size: 0.9em; }
th, td { border: 1px solid #bbb; padding: 3px 7px; text-align: right; }
th { background: #eee; } td.good { color: #11781d; } td.bad { color: #b01010; font-weight: bold; }
tr.best td { font-weight: bold; background: #fff6c8; }
table.small { font-size: 0.78em; } table.compare td { text-align: center; min-width: 3.5em; }
.rate { font-size: 0.75em; color: #333; }
img.figure { max-width: 100%; display: block; margin: 0.5em 0; }
.strip { display: flex; align-items: center; gap: 4px; margin: 3px 0; }
.strip .label { width: 9em; font-family: monospace; }
img.thumb { height: 96px; }
"""

CHECK_SCRIPT = """
window.addEventListener('error', function (e) {
  document.body.setAttribute('data-errors', (e.message || 'error'));
});
window.addEventListener('load', function () {
  var images = document.querySelectorAll('img');
  var shown = 0, broken = 0;
  for (var i = 0; i < images.length; ++i) {
    if (images[i].complete && images[i].naturalWidth > 0) { ++shown; } else { ++broken; }
  }
  document.body.setAttribute('data-images-shown', String(shown));
  document.body.setAttribute('data-images-broken', String(broken));
  document.body.setAttribute('data-report-loaded', 'yes');
});
"""


def build(results, html_path, figures):
    kind, title, runs, grid_keys, compare = load_results(results)
    os.makedirs(figures, exist_ok=True)
    saved = []
    sections = []
    repeats = repeats_of(runs)
    groups = by_setting(repeats)
    ordered = sorted(groups.items(), key=lambda item: item[0])
    shown = ordered[:MAX_GROUP_FIGURES]
    note = ("" if len(ordered) <= MAX_GROUP_FIGURES else
            "<p>Figures for the first %d of %d settings; the tables hold all.</p>"
            % (MAX_GROUP_FIGURES, len(ordered)))

    if repeats:
        # Overview.
        autonomous = sum(1 for r in repeats if r.get("autonomous"))
        sections.append("<h2>Overview</h2><p>%d runs, %d repeats, %d autonomous; %.2f km driven "
                        "in repeats; grid: %s.</p>"
                        % (len(runs), len(repeats), autonomous,
                           sum(r.get("distance_m", 0) for r in repeats) / 1000.0,
                           html.escape(", ".join(grid_keys) or "none")))

        # Inliers per repeat time.
        minimums = min_inliers_in(repeats)
        parts = ["<h2>Localization inliers per repeat time</h2><p>Box: quartiles of the "
                 "localization inliers of a repeat's keyframes, whiskers min and max; red line: "
                 "<span id='min-inliers'>%s</span> inliers, the scenario's "
                 "localization_min_inliers (fewer is a localization failure).</p>"
                 % " or ".join(str(m) for m in minimums), note]
        for n, (setting, group) in enumerate(shown):
            png = save_figure(inliers_box_plot(group, setting_label(setting)), figures,
                              "inliers_%d.png" % n, saved)
            parts.append(img_tag(png, "inliers %s" % setting_label(setting)))
        sections.append("\n".join(parts))

        # Path-tracking error.
        parts = ["<h2>Path-tracking error</h2><p>Ground-truth lateral distance of the vehicle from "
                 "the ground-truth taught path.</p>", note]
        for n, (setting, group) in enumerate(shown):
            png = save_figure(error_figure(group, setting_label(setting)), figures,
                              "error_%d.png" % n, saved)
            parts.append(img_tag(png, "error %s" % setting_label(setting)))
        sections.append("\n".join(parts))

        # Map.
        first_setting, first_group = ordered[0]
        first_runs = [run for run in runs if setting_of(run["params"]) == first_setting] or runs
        png = save_figure(map_figure(first_runs, first_group, setting_label(first_setting)),
                          figures, "map.png", saved)
        sections.append("<h2>Map</h2><p>Top down, world frame: the taught path (ground truth) and "
                        "the repeats (ground truth).</p>" + img_tag(png, "map"))

        # Localization failures (Table II).
        sections.append("<h2>Localization failures</h2><p>As the paper's Table II: over all "
                        "repeats, per localization feature type.</p>" + failure_table(repeats))

        # Controller tuning.
        tuning_html, tuning_json = tuning(runs, grid_keys, figures, saved)
        if tuning_html:
            sections.append("<h2>Controller tuning</h2>" + tuning_html)
            write_atomically(os.path.join(figures, "tuning.json"),
                             json.dumps(tuning_json, indent=1) + "\n")

        # Camera images.
        parts = ["<h2>Camera images per repeat time</h2>", note]
        for n, (setting, group) in enumerate(shown):
            fig = conditions_figure(group)
            if fig is not None:
                png = save_figure(fig, figures, "conditions_%d.png" % n, saved)
                parts.append(img_tag(png, "conditions %s" % setting_label(setting)))
            parts.append("<h3>Strips: %s</h3>" % html.escape(setting_label(setting)))
            for r in group:
                thumbs = "".join(
                    "<img class='thumb' alt='%s' src='data:image/jpeg;base64,%s'>"
                    % (html.escape(os.path.basename(p)), base64.b64encode(thumbnail(p)).decode())
                    for p in repeat_images(r))
                parts.append("<div class='strip'><span class='label'>%s</span>%s</div>"
                             % (html.escape(r.get("datetime", "")), thumbs))
        sections.append("\n".join(parts))

        # Every repeat.
        sections.append("<h2>Every repeat</h2>" + repeats_table(
            sorted(repeats, key=lambda r: (r["setting"], time_of_day(r)))))

    if compare is not None:
        sections.append("<h2>Offline feature comparison</h2>" + compare_tables(compare))

    document = ("<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'><title>%s</title>"
                "<style>%s</style></head><body>\n<h1>vtrbench: %s</h1>\n<p>Results: %s</p>\n%s\n"
                "<script>%s</script>\n</body></html>\n"
                % (html.escape(title), STYLE, html.escape(title), html.escape(results),
                   "\n".join(sections), CHECK_SCRIPT))
    write_atomically(html_path, document)
    return saved


def main(argv):
    if len(argv) != 4:
        print("usage: report.py RESULTS_DIR HTML_FILE FIGURES_DIR", file=sys.stderr)
        return 2
    try:
        build(argv[1], argv[2], argv[3])
    except InputProblem as e:
        print("error: %s" % e, file=sys.stderr)
        return 2
    except (KeyError, ValueError, TypeError) as e:
        print("error: %s: unexpected contents (%s: %s)" % (argv[1], type(e).__name__, e),
              file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
