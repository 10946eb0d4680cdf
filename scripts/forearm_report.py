#!/usr/bin/env python3
"""forearm-report: the TAC study report from one or many session folders.

Finds every TAC results folder (a folder with trials.jsonl, as forearm-task writes it) under the
given paths, and writes an HTML report readable offline with PNG plots and CSV tables:

  - CT and PE per task and device: boxplots of all trials and of participant means, separated by
    participant group (as thesis Fig. 6.13-6.15, 6.19);
  - completion and overshoot rates, ISO 9241-9 throughput (nominal and effective, from each
    folder's summary.json, i.e. computed by the C++ metrics that wrote the trials);
  - the learning curve of the long-term protocol (Fig. 6.20): mean PE and CT per day;
  - latency (set-point -> frame, IMU sample -> frame) from each session's latency.json;
  - with --in-process CSV (forearm-participant --group-study): thesis_table.md, docs/study.md's
    "Simulated figures next to the thesis'" table, the pipeline columns from these results;
  - the questionnaire (every questionnaire.jsonl under the paths, as the operator panel writes it):
    questionnaire_counts.json and diverging stacked bars per figure and group as Fig. 6.16-6.18
    (questionnaire_fig<N>_<group>.png); with --thesis-reference the thesis' figures from its
    answer counts (data/questionnaires/thesis_appendix_a_counts.json) next to them
    (thesis_questionnaire_fig<N>_<group>.png); questionnaire_figures.json holds every bar drawn.

Statistics: a participant mean is the mean over that participant's successful trials of a task
with a device (CT and PE are defined for successful trials only, tac_metrics.hpp); the device
figure is the mean of participant means, as the thesis reports them (§6.3.4). Aborted trials are
not counted anywhere. Only the Python standard library and matplotlib are used.
Training folders (schedule "long-term-day<N>-training") are left out: the thesis recorded no data
during training (§6.3.3).

Example:
  forearm-report sessions/ --out report/
  forearm-report sessions/P01 sessions/P02 --out pilot-report --title "Pilot, Dec 2026"
  forearm-participant --group-study ip.csv && forearm-report sessions/demo-X --in-process ip.csv
  forearm-report sessions/ --out report/ --thesis-reference
"""

import argparse
import csv
import datetime
import html
import json
import math
import os
import statistics
import sys
from collections import defaultdict

plt = None  # matplotlib.pyplot, imported once there is something to plot (it is slow to load)


def import_pyplot():
    global plt
    try:
        import matplotlib

        matplotlib.use("Agg")  # files only, no display
        import matplotlib.pyplot as pyplot
    except ImportError:
        # A pyenv or venv python without Debian's matplotlib: the system one has it (make setup).
        if os.path.realpath(sys.executable) != "/usr/bin/python3" and os.path.exists("/usr/bin/python3"):
            os.execv("/usr/bin/python3", ["/usr/bin/python3", os.path.abspath(__file__)] + sys.argv[1:])
        raise ReportError("matplotlib is missing; run `make setup` (it installs python3-matplotlib)")
    plt = pyplot

DEVICE_ORDER = ["mouse", "imu", "emg4"]
DEVICE_NAMES = {"mouse": "mouse", "imu": "IMU control", "emg4": "four-channel sEMG"}
TASK_ORDER = ["cursor", "prosthesis", "single_dof"]


class ReportError(Exception):
    pass


def progress(text):
    print(f"forearm-report: {text}", file=sys.stderr, flush=True)


# --- reading ------------------------------------------------------------------------------------

def find_results_folders(paths):
    found = []
    for p in paths:
        if not os.path.exists(p):
            raise ReportError(f"{p}: no such file or folder")
        if os.path.isfile(os.path.join(p, "trials.jsonl")):
            found.append(p)
            continue
        for root, _dirs, files in os.walk(p):
            if "trials.jsonl" in files:
                found.append(root)
    return sorted(set(os.path.normpath(f) for f in found))


def read_json_file(path):
    try:
        with open(path) as f:
            return json.load(f)
    except FileNotFoundError:
        return None
    except json.JSONDecodeError as e:
        raise ReportError(f"{path}: not valid JSON ({e})")


def read_results_folder(folder):
    """One TAC results folder: its session line, trials, schedule name, summary, latency."""
    path = os.path.join(folder, "trials.jsonl")
    session, trials, warnings = None, [], []
    with open(path) as f:
        lines = f.read().split("\n")
    for n, line in enumerate(lines, 1):
        if not line.strip():
            continue
        try:
            j = json.loads(line)
        except json.JSONDecodeError:
            # Only the last line may be torn (a crash while writing); anything else is damage.
            if n >= len(lines) - 1:
                warnings.append(f"{path}:{n}: torn last line skipped")
                continue
            raise ReportError(f"{path}:{n}: not valid JSON")
        if j.get("type") == "session":
            session = j
        elif j.get("type") == "trial":
            for field in ("participant_id", "device", "task", "outcome", "run", "trial"):
                if field not in j:
                    raise ReportError(f"{path}:{n}: trial without '{field}'")
            trials.append(j)
    if session is None:
        raise ReportError(f"{path}: no session line (is this a forearm-task results folder?)")
    schedule = read_json_file(os.path.join(folder, "schedule.json")) or {}
    summary = read_json_file(os.path.join(folder, "summary.json")) or {}
    # The viz's latency figures belong to the lab session around the results (…/<session>/tac).
    latency = read_json_file(os.path.join(folder, "latency.json")) or read_json_file(
        os.path.join(os.path.dirname(folder), "latency.json"))
    info = session.get("session", {})
    return {
        "folder": folder,
        "session_id": info.get("session_id", ""),
        "participant_id": info.get("participant_id", ""),
        "group": info.get("group", "") or "unspecified",
        "device": info.get("device", ""),
        "task": session.get("task", ""),
        "schedule_name": schedule.get("name", ""),
        "day": long_term_day(schedule.get("name", "")),
        # The long-term protocol's training list is practice, not data (§6.3.3).
        "training": schedule.get("name", "").endswith("-training"),
        "trials": trials,
        "summary": summary,
        "latency": latency,
        "warnings": warnings,
    }


def long_term_day(schedule_name):
    # tac_schedule names the long-term lists "long-term-day<N>-training" / "-test".
    if not schedule_name.startswith("long-term-day"):
        return None
    digits = schedule_name[len("long-term-day"):].split("-")[0]
    return int(digits) if digits.isdigit() else None


# --- statistics ---------------------------------------------------------------------------------

def finite(values):
    return [v for v in values if v is not None and isinstance(v, (int, float)) and math.isfinite(v)]


def mean_or_none(values):
    v = finite(values)
    return statistics.fmean(v) if v else None


def participant_means(sessions):
    """(task, device, group, participant) -> counts and means over the participant's trials."""
    acc = defaultdict(lambda: {"trials": 0, "successes": 0, "overshoots": 0, "ct": [], "pe": []})
    for s in sessions:
        for t in s["trials"]:
            if t["outcome"] == "aborted":
                continue
            a = acc[(t["task"], t["device"], s["group"], t["participant_id"])]
            a["trials"] += 1
            a["overshoots"] += int(t.get("overshoots") or 0)
            if t["outcome"] == "success":
                a["successes"] += 1
                a["ct"].append(t.get("completion_time_s"))
                a["pe"].append(t.get("path_efficiency"))
    rows = []
    for (task, device, group, pid), a in sorted(acc.items()):
        rows.append({
            "task": task, "device": device, "group": group, "participant_id": pid,
            "trials": a["trials"], "successes": a["successes"],
            "completion_rate": a["successes"] / a["trials"] if a["trials"] else None,
            "overshoot_rate": a["overshoots"] / a["trials"] if a["trials"] else None,
            "mean_ct_s": mean_or_none(a["ct"]), "mean_pe": mean_or_none(a["pe"]),
        })
    return rows


def device_table(pmeans, sessions):
    """(task, device, group) -> mean of participant means, and throughput from the summaries."""
    groups = defaultdict(list)
    for r in pmeans:
        groups[(r["task"], r["device"], r["group"])].append(r)
    tp = defaultdict(lambda: {"nominal": [], "effective": [], "pooled": []})
    for s in sessions:
        whole = [r for r in s["summary"].get("runs", []) if r.get("run") == 0]
        if whole:
            t = whole[0].get("throughput", {})
            tp[(s["task"], s["device"], s["group"])]["nominal"].append(t.get("throughput_nominal_bit_s"))
            tp[(s["task"], s["device"], s["group"])]["effective"].append(t.get("throughput_effective_bit_s"))
            tp[(s["task"], s["device"], s["group"])]["pooled"].append(t.get("throughput_effective_pooled_bit_s"))
    rows = []
    for key in sorted(groups, key=lambda k: (order(TASK_ORDER, k[0]), order(DEVICE_ORDER, k[1]), k[2])):
        rs = groups[key]
        rows.append({
            "task": key[0], "device": key[1], "group": key[2], "participants": len(rs),
            "mean_ct_s": mean_or_none([r["mean_ct_s"] for r in rs]),
            "mean_pe": mean_or_none([r["mean_pe"] for r in rs]),
            "completion_rate": mean_or_none([r["completion_rate"] for r in rs]),
            "overshoot_rate": mean_or_none([r["overshoot_rate"] for r in rs]),
            "throughput_nominal_bit_s": mean_or_none(tp[key]["nominal"]),
            "throughput_effective_bit_s": mean_or_none(tp[key]["effective"]),
            "throughput_effective_pooled_bit_s": mean_or_none(tp[key]["pooled"]),
        })
    return rows


def learning_table(sessions):
    """Long-term protocol: (device, day) -> mean CT and PE over successful trials."""
    acc = defaultdict(lambda: {"ct": [], "pe": [], "participants": set()})
    for s in sessions:
        if s["day"] is None:
            continue
        for t in s["trials"]:
            if t["outcome"] == "success":
                a = acc[(s["device"], s["day"])]
                a["ct"].append(t.get("completion_time_s"))
                a["pe"].append(t.get("path_efficiency"))
                a["participants"].add(t["participant_id"])
    return [{"device": d, "day": day, "participants": len(a["participants"]), "trials": len(a["ct"]),
             "mean_ct_s": mean_or_none(a["ct"]), "mean_pe": mean_or_none(a["pe"])}
            for (d, day), a in sorted(acc.items(), key=lambda kv: (order(DEVICE_ORDER, kv[0][0]), kv[0][1]))]


def latency_table(sessions):
    rows, seen = [], set()
    for s in sessions:
        lat = s["latency"]
        if not lat or id(lat) in seen:
            continue
        seen.add(id(lat))
        for key in ("setpoint_to_frame", "sample_to_frame"):
            if key in lat:
                v = lat[key]
                rows.append({"session_id": s["session_id"], "series": key, "count": v.get("count"),
                             "p50_ms": v.get("p50_ms"), "p99_ms": v.get("p99_ms"), "max_ms": v.get("max_ms"),
                             "frame_period_ms": lat.get("frame_period_ms")})
    return rows


def order(sequence, value):
    return sequence.index(value) if value in sequence else len(sequence)


# --- the thesis table ---------------------------------------------------------------------------

# The rows of docs/study.md's table: (task, device, label of the task, the thesis' figure, §6.3.4). The two-DoF
# figures are the prosthesis users', the single-DoF ones the able-bodied participants'.
THESIS_ROWS = [
    ("cursor", "mouse", "cursor", "faster than IMU"),
    ("cursor", "imu", "cursor", "1.6"),
    ("cursor", "emg4", "cursor", "4.5"),
    ("prosthesis", "imu", "repositioning", "2.3"),
    ("prosthesis", "emg4", "repositioning", "3.8"),
    ("single_dof", "imu", "single-DoF", "0.7 (able-bodied)"),
    ("single_dof", "emg4", "single-DoF", "1.16 (able-bodied)"),
]
TABLE_DEVICE = {"mouse": "mouse", "imu": "IMU", "emg4": "sEMG"}
GROUPS = ("prosthesis-user", "able-bodied")
GROUP_NAMES = {"prosthesis-user": ("prosthesis user", "prosthesis users"),
               "able-bodied": ("able-bodied", "able-bodied")}
IN_PROCESS_FIELDS = ("task", "device", "group", "participants", "ct_mean_s", "pe_mean")


def read_in_process(path):
    """forearm-participant --group-study's CSV: (task, device, group) -> row with numbers."""
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        raise ReportError(f"{path}: cannot read ({e.strerror})")
    cells = {}
    for n, r in enumerate(rows, 2):
        for field in IN_PROCESS_FIELDS:
            if not r.get(field):
                raise ReportError(f"{path}:{n}: no '{field}' (expected forearm-participant --group-study's CSV)")
        try:
            cell = dict(r, participants=int(r["participants"]), ct_mean_s=float(r["ct_mean_s"]),
                        pe_mean=float(r["pe_mean"]))
        except ValueError:
            raise ReportError(f"{path}:{n}: participants, ct_mean_s and pe_mean must be numbers")
        cells[(r["task"], r["device"], r["group"])] = cell
    if not cells:
        raise ReportError(f"{path}: no rows (expected forearm-participant --group-study's CSV)")
    return cells


def thesis_table(devices, trials, in_process, in_process_name, date):
    """The Markdown table: completion time (mean of participant means, s), then cursor-task path
    efficiency, in-process and through the pipeline, per group."""
    pipeline = {(r["task"], r["device"], r["group"]): r for r in devices}
    n = {g: max([r["participants"] for r in devices if r["group"] == g] or [0]) for g in GROUPS}
    ip_n = {g: max([c["participants"] for k, c in in_process.items() if k[2] == g] or [0]) for g in GROUPS}

    def cell(table, key, field):
        r = table.get(key)
        return fmt(r[field]) if r and r.get(field) is not None else "—"

    def pipeline_header(g):
        return f"pipeline: {GROUP_NAMES[g][0 if n[g] == 1 else 1]}"

    lines = [
        f"Written by forearm-report on {date} from {len({r['task'] for r in devices})} task(s) of "
        f"{n['prosthesis-user']} prosthesis user(s) and {n['able-bodied']} able-bodied participant(s) "
        f"through the pipeline ({trials} trials counted) and the in-process study `{in_process_name}` "
        f"({ip_n['prosthesis-user']} prosthesis users, {ip_n['able-bodied']} able-bodied; "
        "`forearm-participant --group-study`).",
        "",
        "Completion time, mean of participant means (s):",
        "",
        "| task | device | thesis | in-process: prosthesis users | in-process: able-bodied | "
        f"{pipeline_header('prosthesis-user')} | {pipeline_header('able-bodied')} |",
        "|---|---|---|---|---|---|---|",
    ]
    for task, device, label, thesis in THESIS_ROWS:
        key = lambda g: (task, device, g)
        lines.append(f"| {label} | {TABLE_DEVICE[device]} | {thesis} | "
                     + " | ".join(cell(in_process, key(g), "ct_mean_s") for g in GROUPS) + " | "
                     + " | ".join(cell(pipeline, key(g), "mean_ct_s") for g in GROUPS) + " |")
    lines += [
        "",
        "Path efficiency, cursor task (thesis: mouse and IMU \"similar\", Fig. 6.13b):",
        "",
        "| device | in-process: prosthesis users | in-process: able-bodied | "
        f"{pipeline_header('prosthesis-user')} | {pipeline_header('able-bodied')} |",
        "|---|---|---|---|---|",
    ]
    for device in DEVICE_ORDER:
        key = lambda g: ("cursor", device, g)
        lines.append(f"| {TABLE_DEVICE[device]} | "
                     + " | ".join(cell(in_process, key(g), "pe_mean") for g in GROUPS) + " | "
                     + " | ".join(cell(pipeline, key(g), "mean_pe") for g in GROUPS) + " |")
    return "\n".join(lines) + "\n"


# --- output -------------------------------------------------------------------------------------

def write_csv(path, rows, fields):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: ("" if r.get(k) is None else r.get(k)) for k in fields})


def boxplot(path, title, ylabel, series):
    """series: list of (label, values). Empty series are drawn as gaps with a note."""
    fig, ax = plt.subplots(figsize=(max(4.0, 1.3 * len(series) + 1.5), 3.6), dpi=100)
    data = [finite(v) or [float("nan")] for _, v in series]
    ax.boxplot(data, labels=[label for label, _ in series], showmeans=True)
    ax.set_title(title, fontsize=10)
    ax.set_ylabel(ylabel)
    ax.grid(axis="y", alpha=0.3)
    plt.setp(ax.get_xticklabels(), fontsize=8)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def learning_plot(path, rows):
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(8, 3.4), dpi=100)
    for device in sorted({r["device"] for r in rows}, key=lambda d: order(DEVICE_ORDER, d)):
        rs = [r for r in rows if r["device"] == device]
        days = [r["day"] for r in rs]
        a1.plot(days, [r["mean_pe"] for r in rs], "o-", label=DEVICE_NAMES.get(device, device))
        a2.plot(days, [r["mean_ct_s"] for r in rs], "o-", label=DEVICE_NAMES.get(device, device))
    a1.set_xlabel("day")
    a1.set_ylabel("mean path efficiency")
    a2.set_xlabel("day")
    a2.set_ylabel("mean completion time, s")
    for a in (a1, a2):
        a.grid(alpha=0.3)
        a.legend(fontsize=8)
    fig.suptitle("Long-term protocol (thesis Fig. 6.20)", fontsize=10)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)


def fmt(v, digits=2):
    if v is None:
        return "–"
    if isinstance(v, float):
        return f"{v:.{digits}f}"
    return str(v)


def html_table(rows, fields, headers):
    out = ["<table><tr>" + "".join(f"<th>{html.escape(h)}</th>" for h in headers) + "</tr>"]
    for r in rows:
        out.append("<tr>" + "".join(f"<td>{html.escape(fmt(r.get(k)))}</td>" for k in fields) + "</tr>")
    out.append("</table>")
    return "\n".join(out)



# --- the questionnaire (thesis Appendix A; Fig. 6.16-6.18) --------------------------------------

FIGURE_TITLES = {"6.16": "cursor positioning task", "6.17": "repositioning of the virtual prosthesis",
                 "6.18": "prosthesis users: the two control schemes compared, and daily life"}


def questionnaire_dirs():
    """Where the instruments and the thesis' counts are: next to the script in the source tree
    (scripts/ -> data/questionnaires) or in the build (bin/ -> share/forearm/questionnaires)."""
    here = os.path.dirname(os.path.realpath(__file__))
    return [os.path.join(here, "..", "data", "questionnaires"),
            os.path.join(here, "..", "share", "forearm", "questionnaires")]


def find_questionnaire_data(file_name):
    for d in questionnaire_dirs():
        p = os.path.join(d, file_name)
        if os.path.isfile(p):
            return os.path.normpath(p)
    raise ReportError(f"{file_name} not found in {' or '.join(os.path.normpath(d) for d in questionnaire_dirs())}")


def load_instrument(name):
    """The instrument whose "name" is `name`, from the shipped files."""
    for d in questionnaire_dirs():
        if not os.path.isdir(d):
            continue
        for f in sorted(os.listdir(d)):
            if f.endswith(".json") and not f.endswith("_counts.json"):
                doc = read_json_file(os.path.join(d, f))
                if isinstance(doc, dict) and doc.get("format") == "forearm-questionnaire" and doc.get("name") == name:
                    return doc
    raise ReportError(f"questionnaire instrument '{name}' (named by the answers) is not among the shipped ones")


def find_questionnaire_files(paths):
    found = []
    for p in paths:
        if os.path.isfile(p) and os.path.basename(p) == "questionnaire.jsonl":
            found.append(p)
            continue
        for root, _dirs, files in os.walk(p):
            if "questionnaire.jsonl" in files:
                found.append(os.path.join(root, "questionnaire.jsonl"))
    return sorted(set(os.path.normpath(f) for f in found))


def read_questionnaire_answers(path):
    """The lines of one questionnaire.jsonl; a torn last line (a crash while writing) is skipped."""
    with open(path) as f:
        lines = f.read().split("\n")
    answers, warnings = [], []
    for i, line in enumerate(lines, 1):
        if not line.strip():
            continue
        try:
            a = json.loads(line)
        except json.JSONDecodeError as e:
            if i >= len(lines) - 1:
                warnings.append(f"{path}:{i}: torn last line skipped")
                continue
            raise ReportError(f"{path}:{i}: not valid JSON ({e})")
        if a.get("format") != "forearm-questionnaire-answer":
            raise ReportError(f"{path}:{i}: format: expected \"forearm-questionnaire-answer\"")
        for k in ("instrument", "participant", "group", "part", "question", "answer"):
            if k not in a:
                raise ReportError(f"{path}:{i}: {k}: missing")
        answers.append(a)
    return answers, warnings


def questionnaire_counts(instrument, answers):
    """Counts per group, part, question and option over participants (each participant's last
    answer counts), in the format of data/questionnaires/thesis_appendix_a_counts.json."""
    last = {}
    for a in answers:
        last[(a["participant"], a["part"], a["question"])] = a
    groups = {}
    participants = defaultdict(set)
    for a in answers:
        participants[a["group"]].add(a["participant"])
    parts = {p["id"]: p for p in instrument["parts"]}
    for (participant, part_id, qid), a in sorted(last.items()):
        part = parts.get(part_id)
        question = next((q for q in part["questions"] if q["id"] == qid), None) if part else None
        if question is None:
            raise ReportError(f"answer of {participant} to {part_id}.{qid}: no such question in {instrument['name']}")
        g = groups.setdefault(a["group"], {"participants": 0, "parts": {}, "numbers": {}})
        if question["type"] == "choice":
            options = instrument["scales"][question["scale"]]["options"]
            c = g["parts"].setdefault(part_id, {}).setdefault(qid, {o: 0 for o in options})
            if a["answer"] not in c:
                raise ReportError(f"answer of {participant} to {part_id}.{qid}: '{a['answer']}' is not an option")
            c[a["answer"]] += 1
        elif question["type"] == "number":
            g["numbers"].setdefault(part_id, {}).setdefault(qid, []).append(a["answer"])
    for group, g in groups.items():
        g["participants"] = len(participants[group])
    return {"format": "forearm-questionnaire-counts", "version": 1, "instrument": instrument["name"],
            "instrument_version": instrument["version"], "groups": groups}


def figure_bars(instrument, counts, figure, group):
    """The bars of one figure for one group: per diverging question of the figure's parts, one bar
    per part (device) that asked it, in the instrument's order."""
    parts = [p for p in instrument["parts"] if p.get("figure") == figure]
    g = counts["groups"].get(group)
    if not parts or g is None:
        return []
    order = []
    for p in parts:
        for q in p["questions"]:
            if q["type"] == "choice" and instrument["scales"][q["scale"]].get("diverging", True) and q["id"] not in order:
                order.append(q["id"])
    bars = []
    for qid in order:
        for p in parts:
            q = next((q for q in p["questions"] if q["id"] == qid), None)
            c = g["parts"].get(p["id"], {}).get(qid)
            if q is None or c is None or sum(c.values()) == 0:
                continue
            bars.append({"part": p["id"], "question": qid, "device": p.get("device", ""), "text": q["text"],
                         "scale": q["scale"], "options": instrument["scales"][q["scale"]]["options"],
                         "counts": {o: c.get(o, 0) for o in instrument["scales"][q["scale"]]["options"]}})
    return bars


def diverging_plot(path, title, bars):
    """Diverging stacked bars (as Fig. 6.16-6.18): each bar's first half of options to the right of
    zero, the second half to the left (the scale's first option outermost right), counts written
    on the segments; a legend per scale under the bars."""
    import textwrap
    n = len(bars)
    fig, ax = plt.subplots(figsize=(11, 0.45 * n + 2.6))
    right = ["#c6dbef", "#6baed6", "#3182bd", "#08519c"]  # light (centre) to dark (outside)
    left = ["#fdd0a2", "#fd8d3c", "#e6550d", "#a63603"]
    labels = []
    scales_seen = {}
    for i, b in enumerate(bars):
        y = n - 1 - i
        options = b["options"]
        first = options[: (len(options) + 1) // 2]
        second = options[(len(options) + 1) // 2:]
        for side, half, palette, text_colour in ((1, list(reversed(first)), right, "black"),
                                                 (-1, second, left, "black")):
            x = 0.0
            for d, o in enumerate(half):  # d: the distance from the centre
                v = b["counts"][o]
                colour = palette[max(0, len(palette) - len(half)) + d] if d < len(palette) else palette[-1]
                if v:
                    ax.barh(y, side * v, left=side * x, color=colour, edgecolor="white")
                    ax.text(side * (x + v / 2), y, str(v), ha="center", va="center", fontsize=7,
                            color=text_colour)
                x += v
        device = DEVICE_NAMES.get(b["device"], b["device"])
        text = " ".join(b["text"].split())
        if len(text) > 95:  # the start and the end, which tells sub-questions apart
            text = text[:52] + " … " + text[-40:]
        labels.append(text + (f"  [{device}]" if device else ""))
        scales_seen.setdefault(b["scale"], options)
    ax.set_yticks(range(n))
    ax.set_yticklabels(list(reversed(labels)), fontsize=7)
    ax.axvline(0, color="black", linewidth=0.8)
    ax.set_xlabel("participants (first half of each scale to the right, second half to the left)")
    fig.suptitle(textwrap.fill(title, 130), fontsize=10)
    legend = "; ".join(f"{s}: " + " | ".join(o) for s, o in scales_seen.items())
    fig.text(0.01, 0.01, textwrap.fill(legend, 180), fontsize=6, va="bottom")
    lim = max([sum(b["counts"].values()) for b in bars] + [1])
    ax.set_xlim(-lim, lim)
    ax.xaxis.set_major_formatter(plt.FuncFormatter(lambda v, _pos: f"{abs(v):g}"))
    fig.tight_layout(rect=(0, 0.08, 1, 0.96))
    fig.savefig(path, dpi=90)
    plt.close(fig)


def questionnaire_figures(instrument, counts, out, prefix, source):
    """Draws every figure with data for every group; returns the figures' records."""
    drawn = []
    for figure in sorted({p["figure"] for p in instrument["parts"] if p.get("figure")}):
        for group in sorted(counts["groups"]):
            bars = figure_bars(instrument, counts, figure, group)
            if not bars:
                continue
            name = f"{prefix}fig{figure}_{group}.png"
            title = f"{source}: Fig. {figure}, {FIGURE_TITLES.get(figure, '')} ({GROUP_NAMES[group][1] if group in GROUP_NAMES else group}, n = {counts['groups'][group]['participants']})"
            diverging_plot(os.path.join(out, name), title, bars)
            drawn.append({"file": name, "figure": figure, "group": group, "source": source,
                          "bars": [{k: b[k] for k in ("part", "question", "device", "counts")} for b in bars]})
    return drawn


def questionnaire_report(paths, out, thesis_reference):
    """The questionnaire section: counts, figures and the HTML parts; [] when there is nothing."""
    files = find_questionnaire_files(paths)
    if not files and not thesis_reference:
        return []
    import_pyplot()
    os.makedirs(out, exist_ok=True)
    html_parts = ["<h2>Questionnaire (thesis Appendix A)</h2>"]
    figures = []
    instrument = None
    if files:
        answers = []
        for f in files:
            a, warnings = read_questionnaire_answers(f)
            for w in warnings:
                progress("warning: " + w)
            answers.extend(a)
        names = sorted({a["instrument"] for a in answers})
        if len(names) > 1:
            raise ReportError(f"the answers come from different instruments ({', '.join(names)}): report them apart")
        if names:
            instrument = load_instrument(names[0])
            counts = questionnaire_counts(instrument, answers)
            with open(os.path.join(out, "questionnaire_counts.json"), "w") as f:
                json.dump(counts, f, indent=1, ensure_ascii=False)
            figures += questionnaire_figures(instrument, counts, out, "questionnaire_", "these sessions")
            html_parts.append(f"<p>{len(answers)} answers from {len(files)} questionnaire.jsonl file(s), "
                              f"{len({a['participant'] for a in answers})} participant(s); counts in "
                              "<a href='questionnaire_counts.json'>questionnaire_counts.json</a> "
                              "(each participant's last answer to a question counts).</p>")
    if thesis_reference:
        path = find_questionnaire_data("thesis_appendix_a_counts.json") if thesis_reference is True else thesis_reference
        reference = read_json_file(path)
        if not isinstance(reference, dict) or reference.get("format") != "forearm-questionnaire-counts":
            raise ReportError(f"{path}: format: expected \"forearm-questionnaire-counts\"")
        ref_instrument = load_instrument(reference["instrument"])
        instrument = instrument or ref_instrument
        figures += questionnaire_figures(ref_instrument, reference, out, "thesis_questionnaire_", "thesis")
    with open(os.path.join(out, "questionnaire_figures.json"), "w") as f:
        json.dump({"format": "forearm-questionnaire-figures", "version": 1, "figures": figures}, f, indent=1,
                  ensure_ascii=False)
    for figure in sorted({d["figure"] for d in figures}):
        html_parts.append(f"<h3>Fig. {figure}: {html.escape(FIGURE_TITLES.get(figure, ''))}</h3>")
        for group in sorted({d["group"] for d in figures if d["figure"] == figure}):
            row = [d for d in figures if d["figure"] == figure and d["group"] == group]
            html_parts.append("<div>" + "".join(
                f"<img src='{html.escape(d['file'])}' alt='{html.escape(d['file'])}' width='540'>" for d in row) + "</div>")
    progress(f"questionnaire: {len(figures)} figure(s)")
    return html_parts


def write_questionnaire_only(paths, out, title, thesis_reference):
    parts = questionnaire_report(paths, out, thesis_reference)
    with open(os.path.join(out, "index.html"), "w") as f:
        f.write(f"<!doctype html><html><head><meta charset='utf-8'><title>{html.escape(title)}</title></head><body>"
                f"<h1>{html.escape(title)}</h1><p>No TAC results under these paths; the questionnaire only.</p>\n"
                + "\n".join(parts) + "\n</body></html>\n")
    print(f"report: {os.path.join(out, 'index.html')}")


def make_report(paths, out, title, in_process_path=None, thesis_reference=None):
    in_process = read_in_process(in_process_path) if in_process_path else None
    folders = find_results_folders(paths)
    if not folders and in_process is None and (thesis_reference or find_questionnaire_files(paths)):
        return write_questionnaire_only(paths, out, title, thesis_reference)
    if not folders:
        raise ReportError(f"no TAC results (trials.jsonl) or questionnaire answers under {', '.join(paths)}: "
                          "run a task with forearm-task or forearm-lab --task first")
    import_pyplot()
    progress(f"reading {len(folders)} results folder(s)")
    sessions = []
    for i, f in enumerate(folders, 1):
        sessions.append(read_results_folder(f))
        for w in sessions[-1]["warnings"]:
            progress("warning: " + w)
        if i % 20 == 0 or i == len(folders):
            progress(f"  read {i}/{len(folders)}")
    os.makedirs(out, exist_ok=True)
    training = [s for s in sessions if s["training"]]
    if training:
        progress(f"{len(training)} training folder(s) (long-term protocol, §6.3.3) left out of the figures")
    sessions = [s for s in sessions if not s["training"]]
    if not sessions:
        raise ReportError("only training results found: the report evaluates the test blocks")

    all_trials = []
    for s in sessions:
        for t in s["trials"]:
            all_trials.append(dict(t, group=s["group"], day=s["day"], folder=s["folder"]))
    pmeans = participant_means(sessions)
    devices = device_table(pmeans, sessions)
    learning = learning_table(sessions)
    latency = latency_table(sessions)

    write_csv(os.path.join(out, "trials.csv"), all_trials,
              ["participant_id", "group", "device", "task", "day", "session_id", "run", "trial", "kind",
               "outcome", "completion_time_s", "path_efficiency", "overshoots", "folder"])
    write_csv(os.path.join(out, "participant_means.csv"), pmeans,
              ["task", "device", "group", "participant_id", "trials", "successes", "completion_rate",
               "overshoot_rate", "mean_ct_s", "mean_pe"])
    write_csv(os.path.join(out, "devices.csv"), devices,
              ["task", "device", "group", "participants", "mean_ct_s", "mean_pe", "completion_rate",
               "overshoot_rate", "throughput_nominal_bit_s", "throughput_effective_bit_s",
               "throughput_effective_pooled_bit_s"])
    write_csv(os.path.join(out, "learning.csv"), learning,
              ["device", "day", "participants", "trials", "mean_ct_s", "mean_pe"])
    write_csv(os.path.join(out, "latency.csv"), latency,
              ["session_id", "series", "count", "p50_ms", "p99_ms", "max_ms", "frame_period_ms"])

    # Plots: per task, CT and PE, all trials and participant means, per device and group.
    sections, plots = [], []
    tasks = sorted({t["task"] for t in all_trials}, key=lambda x: order(TASK_ORDER, x))
    for task in tasks:
        keys = sorted({(t["device"], t["group"]) for t in all_trials if t["task"] == task},
                      key=lambda k: (k[1], order(DEVICE_ORDER, k[0])))
        for metric, ylabel, field in (("ct", "completion time, s", "completion_time_s"),
                                      ("pe", "path efficiency", "path_efficiency")):
            label = lambda k: f"{DEVICE_NAMES.get(k[0], k[0])}\n{k[1]}"
            trial_series = [(label(k), [t.get(field) for t in all_trials
                                        if t["task"] == task and (t["device"], t["group"]) == k
                                        and t["outcome"] == "success"]) for k in keys]
            mean_series = [(label(k), [r["mean_ct_s" if metric == "ct" else "mean_pe"] for r in pmeans
                                       if r["task"] == task and (r["device"], r["group"]) == k]) for k in keys]
            for kind, series in (("trials", trial_series), ("participants", mean_series)):
                name = f"{task}_{metric}_{kind}.png"
                plots.append((os.path.join(out, name), f"{task}: {ylabel}, "
                              f"{'all trials' if kind == 'trials' else 'participant means'}", ylabel, series))
                sections.append((task, name))
    for i, (path, t, ylabel, series) in enumerate(plots, 1):
        boxplot(path, t, ylabel, series)
        progress(f"  plot {i}/{len(plots)}")
    if learning:
        learning_plot(os.path.join(out, "learning_curve.png"), learning)

    # HTML, relative links only, so the folder can be copied and opened anywhere.
    parts = [f"<!doctype html><html><head><meta charset='utf-8'><title>{html.escape(title)}</title>",
             "<style>body{font-family:sans-serif;max-width:1100px;margin:2em auto;}"
             "table{border-collapse:collapse;margin:1em 0;}td,th{border:1px solid #ccc;padding:3px 8px;"
             "text-align:right;}th{background:#eee;}img{margin:4px;border:1px solid #ddd;}</style></head><body>",
             f"<h1>{html.escape(title)}</h1>",
             f"<p>{len(folders)} results folder(s), {len({r['participant_id'] for r in pmeans})} participant(s), "
             f"{sum(1 for t in all_trials if t['outcome'] != 'aborted')} trials counted "
             f"({sum(1 for t in all_trials if t['outcome'] == 'aborted')} aborted, not counted). "
             "Device figures are means of participant means over successful trials (thesis §6.3.4); "
             "CT eq. 5.23, PE eq. 5.22 as each results folder's metrics.json defines them.</p>",
             "<h2>Devices</h2>",
             html_table(devices, ["task", "device", "group", "participants", "mean_ct_s", "mean_pe",
                                  "completion_rate", "overshoot_rate", "throughput_nominal_bit_s",
                                  "throughput_effective_bit_s", "throughput_effective_pooled_bit_s"],
                        ["task", "device", "group", "participants", "CT (s)", "PE", "completion",
                         "overshoots/trial", "TP nominal (bit/s)", "TP effective, ISO per condition (bit/s)",
                         "TP effective pooled, not ISO (bit/s)"]),
             "<p>Tables: <a href='devices.csv'>devices.csv</a>, "
             "<a href='participant_means.csv'>participant_means.csv</a>, <a href='trials.csv'>trials.csv</a>, "
             "<a href='learning.csv'>learning.csv</a>, <a href='latency.csv'>latency.csv</a>.</p>"]
    for task in tasks:
        parts.append(f"<h2>{html.escape(task)} task</h2>")
        parts.extend(f"<img src='{html.escape(name)}' alt='{html.escape(name)}'>" for t, name in sections if t == task)
    parts.append("<h2>Participants</h2>")
    parts.append(html_table(pmeans, ["participant_id", "group", "task", "device", "trials", "successes",
                                     "completion_rate", "overshoot_rate", "mean_ct_s", "mean_pe"],
                            ["participant", "group", "task", "device", "trials", "successes", "completion",
                             "overshoots/trial", "CT (s)", "PE"]))
    if learning:
        parts.append("<h2>Long-term protocol</h2><img src='learning_curve.png' alt='learning curve'>")
        parts.append(html_table(learning, ["device", "day", "participants", "trials", "mean_ct_s", "mean_pe"],
                                ["device", "day", "participants", "trials", "CT (s)", "PE"]))
    parts.append("<h2>Latency</h2>")
    if latency:
        parts.append(html_table(latency, ["session_id", "series", "count", "p50_ms", "p99_ms", "max_ms",
                                          "frame_period_ms"],
                                ["session", "series", "frames", "p50 (ms)", "p99 (ms)", "max (ms)",
                                 "frame period (ms)"]))
    else:
        parts.append("<p>No latency figures (latency.json) next to these results.</p>")
    parts.extend(questionnaire_report(paths, out, thesis_reference))
    parts.append("</body></html>\n")
    with open(os.path.join(out, "index.html"), "w") as f:
        f.write("\n".join(parts))

    # The short table on stdout.
    print(f"{'task':<11} {'device':<7} {'group':<16} {'n':>3} {'CT s':>6} {'PE':>5} {'compl':>6}")
    for r in devices:
        print(f"{r['task']:<11} {r['device']:<7} {r['group'][:16]:<16} {r['participants']:>3} "
              f"{fmt(r['mean_ct_s']):>6} {fmt(r['mean_pe']):>5} {fmt(r['completion_rate']):>6}")
    if in_process is not None:
        date = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d")
        path = os.path.join(out, "thesis_table.md")
        with open(path, "w") as f:
            f.write(thesis_table(devices, sum(r["trials"] for r in pmeans), in_process, os.path.basename(in_process_path), date))
        print(f"thesis table: {path}")
    print(f"report: {os.path.join(out, 'index.html')}")


def main(argv=None):
    parser = argparse.ArgumentParser(
        prog="forearm-report",
        description="The TAC study report (HTML with PNG plots and CSV tables) from session folders.",
        epilog="Example: forearm-report sessions/ --out report/   (every trials.jsonl under sessions/)",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("paths", nargs="+", help="session folders, results folders, or folders holding them")
    parser.add_argument("--out", default="report", help="output folder (default: report)")
    parser.add_argument("--title", default="forearm TAC report", help="report title")
    parser.add_argument("--in-process", metavar="CSV",
                        help="forearm-participant --group-study's CSV: also write thesis_table.md, the "
                             "simulated figures next to the thesis' (docs/study.md), these results as the pipeline")
    parser.add_argument("--thesis-reference", nargs="?", const=True, default=None, metavar="COUNTS",
                        help="also draw the thesis' questionnaire figures (Fig. 6.16-6.18) from its answer "
                             "counts (default: the shipped thesis_appendix_a_counts.json) next to the sessions'")
    args = parser.parse_args(argv)
    try:
        make_report(args.paths, args.out, args.title, args.in_process, args.thesis_reference)
    except ReportError as e:
        print(f"forearm-report: error: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
