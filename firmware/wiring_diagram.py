#!/usr/bin/env python3
"""Draws firmware/wiring.png, the forearm IMU board's wiring: a 5 V ATmega32u4 board (SparkFun
Pro Micro pin names, Arduino Leonardo in brackets), a BMX055 breakout on I2C through a level
shifter, and two optional sEMG envelope sensors. Run: python3 firmware/wiring_diagram.py"""
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
from matplotlib.patches import FancyBboxPatch

HERE = os.path.dirname(os.path.abspath(__file__))

fig, ax = plt.subplots(figsize=(10, 6.6), dpi=80)
ax.set_xlim(0, 100)
ax.set_ylim(-8, 60)
ax.axis("off")


def board(x, y, w, h, title, left=(), right=(), color="#f2f2f2"):
    """A box with labelled pins on its left and right edges; answers {name: (x, y)} of the pins."""
    ax.add_patch(FancyBboxPatch((x, y), w, h, boxstyle="round,pad=0.4", fc=color, ec="black", lw=1.2))
    ax.text(x + w / 2, y + h + 1.4, title, ha="center", va="bottom", fontsize=10, weight="bold")
    ends = {}
    for pins, px, align, dx in ((left, x, "left", 1), (right, x + w, "right", -1)):
        step = h / (len(pins) + 1)
        for i, pin in enumerate(pins):
            py = y + h - step * (i + 1)
            ax.plot([px], [py], "ks", ms=4)
            ax.text(px + dx, py, pin, ha=align, va="center", fontsize=8.5, family="monospace")
            ends[(pin.split()[0], "L" if px == x else "R")] = (px, py)
    return ends


mcu = board(3, 8, 22, 40, "ATmega32u4, 5 V / 16 MHz\nPro Micro [Leonardo]",
            right=["VCC [5V]", "GND", "D2 [SDA]", "D3 [SCL]", "A0", "A1"], color="#dfe9f5")
sh = board(40, 30, 16, 18, "I2C level shifter\n(BSS138, 4 channels)",
           left=["HV", "GND", "HV1", "HV2"], right=["LV", "GND", "LV1", "LV2"])
imu = board(74, 30, 18, 18, "BMX055 breakout\n(or BMI055)", left=["3V3", "GND", "SDA", "SCL"], color="#e4f2df")
emg0 = board(74, 12, 18, 9, "sEMG envelope 0\n(MyoWare, optional)", left=["ENV", "GND", "+5V"], color="#f8e8e0")
emg1 = board(74, -5, 18, 9, "sEMG envelope 1\n(optional)", left=["ENV", "GND", "+5V"], color="#f8e8e0")


def wire(a, b, color, via, label=None):
    ax.plot([a[0], via, via, b[0]], [a[1], a[1], b[1], b[1]], color=color, lw=1.8)
    if label:
        ax.text(via + 0.6, (a[1] + b[1]) / 2, label, fontsize=7.5, color=color, va="center")


m = lambda p: mcu[(p, "R")]
wire(m("VCC"), sh[("HV", "L")], "red", 31)
wire(m("GND"), sh[("GND", "L")], "black", 33)
wire(m("D2"), sh[("HV1", "L")], "tab:blue", 35, "SDA")
wire(m("D3"), sh[("HV2", "L")], "tab:green", 37, "SCL")
wire(sh[("LV", "R")], imu[("3V3", "L")], "orange", 62, "3.3 V")
wire(sh[("GND", "R")], imu[("GND", "L")], "black", 64)
wire(sh[("LV1", "R")], imu[("SDA", "L")], "tab:blue", 66)
wire(sh[("LV2", "R")], imu[("SCL", "L")], "tab:green", 68)
wire(m("A0"), emg0[("ENV", "L")], "purple", 58, "A0")
wire(m("A1"), emg1[("ENV", "L")], "magenta", 56, "A1")
ax.text(40, 25, "LV: 3.3 V from the breakout's regulator\n(or the Leonardo's 3V3 pin)", fontsize=7.5, color="#444")
ax.text(3, 2, "EMG sensors: +5V to VCC, GND to GND.\nBuild with FA_EMG_CHANNELS=1 or 2\nonly when they are fitted.\n\n"
              "A breakout with its own regulator and\nlevel shifting needs no shifter:\nVCC-5V, GND, SDA-D2, SCL-D3.",
        fontsize=7.5, va="top")
fig.savefig(os.path.join(HERE, "wiring.png"), bbox_inches="tight")
