#!/usr/bin/env python3
"""Reference intervals for test_allan_confidence, from allantools (Greenhall's edf, Riley's
lag-1 ACF noise identification): the peer implementation of what Stable32 does.

Not run by the tests (they need no network or allantools); regenerate the two CSV files with
    python3 -m venv /tmp/at-venv && /tmp/at-venv/bin/pip install allantools==2024.6
    /tmp/at-venv/bin/python test/noise/data/make_allan_reference.py test/noise/data

Records: 4096 rate samples at τ0 = 1 s of each power-law noise (Kasdin & Walter's generator in
allantools.noise_kasdin, phase exponent b = α − 2), seed 16. For each record, octave m and both
ADEV kinds: the ADEV, the noise α that allantools.autocorr_noise_id finds on the phase (empty
when fewer than 30 decimated points: Riley's method does not apply there), Greenhall's edf for
the α found (edf_id: by ACF, else by B1) and for the record's true α (edf_true; empty where allantools has no formula:
white PM with ⌈M/S⌉ ≤ 2), the 68.3 % interval from edf_id, and below 30 points the α that
allantools' B1 ratio and R(n) functions give by Stable32's rule (alpha_b1).
"""
import sys

import allantools as at
import allantools.ci as ci
import allantools.noise_kasdin as nk
import numpy as np

NOISES = [("white_pm", 2), ("flicker_pm", 1), ("white", 0), ("flicker", -1), ("random_walk", -2)]
N = 4096
CONF = 0.683


def b1_noise_id(x, m):
    """Stable32's rule below 30 points, from allantools' B1 and R(n) pieces: the B1 ratio
    picks μ between the geometric-mean boundaries; μ = −2 (PM) is split by R(n)."""
    n = (len(x) - 1) // m
    b1 = ci.b1(x, m, 1.0)
    for b_hi, alpha in ((-3, -2), (-2, -1), (-1, 0)):  # boundary below b_hi − 1's B1
        if b1 > ci.b1_boundary(b_hi, n):
            return alpha
    if 3 * m > len(x) - 1:
        return 2  # no Mod σ² here: white PM, as forearm
    return 2 if ci.rn(x, m, 1.0) < ci.rn_boundary(m, 0) else 1


def main(out_dir):
    np.random.seed(16)
    records = {}
    for name, alpha in NOISES:
        g = nk.Noise(nr=2 * N, qd=1.0, b=alpha - 2)
        g.generateNoise()
        x = g.time_series[: N + 1]
        y = np.diff(x)
        records[name] = y / np.std(y)
    with open(f"{out_dir}/allan_power_law_records.csv", "w") as f:
        f.write(",".join(n for n, _ in NOISES) + "\n")
        for k in range(N):
            f.write(",".join("%.10g" % records[n][k] for n, _ in NOISES) + "\n")
    with open(f"{out_dir}/allan_power_law_reference.csv", "w") as f:
        f.write("# allantools %s; make_allan_reference.py\n" % at.__version__)
        f.write("noise,mode,m,adev,alpha_id,edf_id,edf_true,ci_lo,ci_hi,alpha_b1\n")
        for name, alpha in NOISES:
            y = records[name]
            x = np.concatenate([[0.0], np.cumsum(y)])
            m = 1
            while m <= N // 2:
                for mode, fn, ovl in (("overlapping", at.oadev, True),
                                      ("non_overlapping", at.adev, False)):
                    try:
                        taus, devs, _, _ = fn(x, rate=1.0, data_type="phase", taus=[float(m)])
                    except UserWarning:  # allantools refuses τ with a single difference
                        continue
                    dev = devs[0]
                    try:
                        a_id = ci.autocorr_noise_id(x, m, data_type="phase", dmin=0, dmax=2)[0]
                        a_id = min(max(a_id, -2), 2)  # ADEV's range, as Stable32
                    except NotImplementedError:
                        a_id = None
                    a_b1 = b1_noise_id(x, m) if a_id is None else None

                    def edf(a):
                        try:
                            return ci.edf_greenhall(alpha=a, d=2, m=m, N=len(x),
                                                    overlapping=ovl, modified=False)
                        except NotImplementedError:
                            return None
                    e_id = edf(a_id if a_id is not None else a_b1)
                    e_true = edf(alpha)
                    lo = hi = None
                    if e_id is not None:
                        lo, hi = ci.confidence_interval(dev, e_id, CONF)
                    cells = [name, mode, str(m), "%.12g" % dev,
                             "" if a_id is None else str(a_id),
                             "" if e_id is None else "%.8g" % e_id,
                             "" if e_true is None else "%.8g" % e_true,
                             "" if lo is None else "%.12g" % lo,
                             "" if hi is None else "%.12g" % hi,
                             "" if a_b1 is None else str(a_b1)]
                    f.write(",".join(cells) + "\n")
                m *= 2


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else ".")
