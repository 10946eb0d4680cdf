#!/usr/bin/env python3
"""Plots of a forearm-allan output folder (thesis Fig. 6.1/6.8, 6.2/6.9/6.10, 6.11, 6.6).

Usage: python3 scripts/allan_plots.py [--wait] DIR
Reads DIR/adev.csv, DIR/noise.json and, when present, drift.csv, drift_end.csv,
position_paths.csv, temperature.csv; writes adev.png, drift.png, position.png, temperature.png.
--wait: import first, then wait for a line on stdin before reading DIR (forearm-allan starts
the script with its analysis, so matplotlib's import overlaps the ADEV; end of input without
a line: exit without plotting). The figures are drawn in parallel processes.
Needs numpy and matplotlib (Debian: python3-numpy python3-matplotlib; scripts/setup.sh).
"""
import csv
import json
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.ticker import LogLocator, NullFormatter  # noqa: E402
import numpy as np  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def plot_adev(d, noise):
    rows = read_csv(os.path.join(d, "adev.csv"))
    axes = [a["axis"] for a in noise["axes"]]
    groups = [("gyro", "rad/s", [a for a in axes if a.startswith("g")]),
              ("accelerometer", "m/s$^2$", [a for a in axes if a.startswith("a")])]
    groups = [g for g in groups if g[2]]
    fig, plots = plt.subplots(1, len(groups), figsize=(7 * len(groups), 5), squeeze=False)
    conf = noise["allan"]["confidence"]
    for ax, (name, unit, names) in zip(plots[0], groups):
        for axis in names:
            r = [x for x in rows if x["axis"] == axis]
            tau = np.array([float(x["tau_s"]) for x in r])
            adev = np.array([float(x["adev"]) for x in r])
            lo = np.array([float(x["ci_lo"]) for x in r])
            hi = np.array([float(x["ci_hi"]) for x in r])
            line, = ax.loglog(tau, adev, label=axis)
            ax.fill_between(tau, lo, hi, color=line.get_color(), alpha=0.25, linewidth=0)
            a = next(x for x in noise["axes"] if x["axis"] == axis)
            rw = a.get("angular_random_walk") or a.get("velocity_random_walk")
            key = "arw_rad_per_sqrt_s" if "angular_random_walk" in a else "vrw_m_s_per_sqrt_s"
            if rw.get(key):
                t = np.array([tau[0], min(tau[-1], 100.0)])
                ax.loglog(t, rw[key] / np.sqrt(t), "--", color=line.get_color(), linewidth=0.8)
            rrw = a["rate_random_walk"]
            rkey = [k for k in rrw if k.startswith("rrw_") and k.endswith("per_sqrt_s")]
            if rkey and rrw.get(rkey[0]):
                t = np.array([rrw["fit_tau_lo_s"] / 3, tau[-1]])
                ax.loglog(t, rrw[rkey[0]] * np.sqrt(t / 3), ":", color=line.get_color(), linewidth=0.8)
            bi = a["bias_instability"]
            mkey = "adev_min_rad_s" if "adev_min_rad_s" in bi else "adev_min_m_s2"
            ax.plot([bi["tau_at_min_s"]], [bi[mkey]], "o", color=line.get_color(), markersize=4)
        ax.set_xlabel("averaging time $\\tau$ (s)")
        ax.set_ylabel(f"Allan deviation ({unit})")
        ax.set_title(f"{name}: ADEV, {conf:.3g} confidence band, fits (dashed -1/2, dotted +1/2)",
                     fontsize=10)
        # Minor ticks at 2 and 5 only: each tick is an object with its grid line, and the default
        # eight per decade over six decades are slow to draw.
        for axis_ in (ax.xaxis, ax.yaxis):
            axis_.set_minor_locator(LogLocator(subs=(2.0, 5.0)))
            axis_.set_minor_formatter(NullFormatter())
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(loc="lower left")
    # Fixed margins: tight_layout would measure every log tick label first, which is slow.
    fig.subplots_adjust(left=0.07, right=0.98, bottom=0.11, top=0.93, wspace=0.18)
    fig.savefig(os.path.join(d, "adev.png"), dpi=110)
    plt.close(fig)


def plot_drift(d):
    path = os.path.join(d, "drift.csv")
    if not os.path.exists(path):
        return False
    rows = read_csv(path)
    ends = read_csv(os.path.join(d, "drift_end.csv"))
    quantities = [q for q in ("angle_rad", "velocity_m_s", "position_m") if any(r["quantity"] == q for r in rows)]
    fig, plots = plt.subplots(len(quantities), 4, figsize=(18, 4.2 * len(quantities)), squeeze=False)
    for row, q in zip(plots, quantities):
        e = [x for x in ends if x["quantity"] == q]
        pts = np.array([[float(x["x"]), float(x["y"]), float(x["z"])] for x in e])
        pred_end = {}
        for axis in "xyz":
            r = [x for x in rows if x["quantity"] == q and x["axis"] == axis]
            pred_end[axis] = float(r[-1]["predicted_std"])
        for k, (i, j) in enumerate([(0, 1), (1, 2), (0, 2)]):
            ax = row[k]
            ax.plot(pts[:, i], pts[:, j], ".", markersize=2, color="gray")
            cov = np.cov(pts[:, [i, j]].T)
            w, v = np.linalg.eigh(cov)
            th = np.linspace(0, 2 * math.pi, 200)
            ell = (v @ np.diag(np.sqrt(np.maximum(w, 0))) @ np.array([np.cos(th), np.sin(th)]))
            mean = pts[:, [i, j]].mean(axis=0)
            ax.plot(mean[0] + ell[0], mean[1] + ell[1], "r", label="observed 1$\\sigma$")
            ax.plot(pred_end["xyz"[i]] * np.cos(th), pred_end["xyz"[j]] * np.sin(th), "y", label="predicted 1$\\sigma$")
            ax.set_xlabel(f"{q} {'xyz'[i]}")
            ax.set_ylabel(f"{q} {'xyz'[j]}")
            ax.axis("equal")
            ax.locator_params(nbins=4)
            if k == 0:  # one legend per row: the three scatter panels share it
                ax.legend(fontsize=7)
        ax = row[3]
        r = [x for x in rows if x["quantity"] == q and x["axis"] == "x"]
        t = np.array([float(x["t_s"]) for x in r])
        ax.plot(t, [float(x["observed_std"]) for x in r], "r", label="observed std (x)")
        ax.plot(t, [float(x["predicted_std"]) for x in r], "y", label="predicted, eq. 5.4/5.5")
        ax.plot(t, [float(x["predicted_std_with_bias_bin"]) for x in r], "y--", label="predicted incl. bias-bin error")
        ax.set_xlabel("t (s)")
        ax.set_ylabel(f"std of {q}")
        ax.legend(fontsize=7)
    fig.suptitle(f"drift of {len(pts)} static streams after each bin")
    fig.subplots_adjust(left=0.05, right=0.99, bottom=0.06, top=0.94, wspace=0.3, hspace=0.3)
    fig.savefig(os.path.join(d, "drift.png"), dpi=90)
    plt.close(fig)
    return True


def plot_position(d):
    path = os.path.join(d, "position_paths.csv")
    if not os.path.exists(path):
        return False
    rows = read_csv(path)
    fig = plt.figure(figsize=(7, 6))
    ax = fig.add_subplot(projection="3d")
    for p in sorted({r["path"] for r in rows}):
        r = [x for x in rows if x["path"] == p]
        ax.plot([float(x["x_m"]) for x in r], [float(x["y_m"]) for x in r], [float(x["z_m"]) for x in r],
                label=f"path {p}")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    ax.set_title("position error paths from white gyro + accelerometer noise")
    ax.legend()
    fig.savefig(os.path.join(d, "position.png"), dpi=100)
    plt.close(fig)
    return True


def plot_temperature(d):
    path = os.path.join(d, "temperature.csv")
    if not os.path.exists(path):
        return False
    rows = read_csv(path)
    cols = [c for c in rows[0] if c not in ("temp_c", "n")]
    fig, ax = plt.subplots(figsize=(7, 5))
    t = np.array([float(r["temp_c"]) for r in rows])
    for c in cols:
        v = np.array([float(r[c]) for r in rows])
        ax.plot(t, v - v[0], ".-", label=c)
    ax.set_xlabel("temperature (°C)")
    ax.set_ylabel("bias change from the coolest bin (SI units)")
    ax.legend()
    fig.savefig(os.path.join(d, "temperature.png"), dpi=100)
    plt.close(fig)
    return True


def main():
    args = sys.argv[1:]
    wait = args[:1] == ["--wait"]
    if wait:
        args = args[1:]
    if len(args) != 1:
        print(__doc__, file=sys.stderr)
        return 2
    d = args[0]
    if wait:
        from mpl_toolkits.mplot3d import Axes3D  # noqa: F401  (its import, while waiting)
        if not sys.stdin.readline():
            return 0  # forearm-allan stopped before its output was written
    with open(os.path.join(d, "noise.json")) as f:
        noise = json.load(f)
    jobs = [lambda: plot_adev(noise=noise, d=d), lambda: plot_drift(d),
            lambda: plot_position(d), lambda: plot_temperature(d)]
    # One process per figure after the imports (fork shares them): the figures are independent.
    children = []
    for job in jobs[1:]:
        pid = os.fork()
        if pid == 0:
            code = 0
            try:
                job()
            except BaseException:  # noqa: B036  (report, then leave the child without cleanup)
                import traceback
                traceback.print_exc()
                code = 1
            os._exit(code)
        children.append(pid)
    jobs[0]()
    failed = 0
    for pid in children:
        _, status = os.waitpid(pid, 0)
        failed += status != 0
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
