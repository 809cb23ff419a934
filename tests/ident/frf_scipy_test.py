"""The H1 FRF and coherence of `mla ident frf` against scipy.signal (csd, welch, coherence with
the same segments: nperseg = nfft, noverlap = floor(overlap nfft), window='hann',
detrend='constant'), to 1e-9 relative, on seeded random records.

Usage: /usr/bin/python3 frf_scipy_test.py MLA_BINARY WORK_DIR. Exit 77 (skipped) without scipy.
"""
import json
import math
import os
import subprocess
import sys

try:
    import numpy as np
    import scipy.signal as sig
except ImportError as e:  # the oracle is missing: skip, saying why
    print(f"frf_scipy_test: SKIP: numpy/scipy not importable ({e})")
    sys.exit(77)

mla, work = sys.argv[1], sys.argv[2]
os.makedirs(work, exist_ok=True)
rng = np.random.default_rng(20170)
worst_h = worst_c = 0.0
cases = [(1000.0, 4096, 256, 0.5), (256.0, 3000, 333, 0.75), (50.0, 2048, 64, 0.0),
         (10.0, 1500, 128, 0.9)]
for fs, n, nfft, overlap in cases:
    x = rng.standard_normal(n) + 0.3
    b, a = sig.butter(2, 0.2)
    y = sig.lfilter(b, a, x) + 0.05 * rng.standard_normal(n) - 1.0
    t = np.arange(n) / fs
    data = os.path.join(work, f"rec_{nfft}.csv")
    with open(data, "w") as f:
        f.write("t,force,velocity\n")
        for row in zip(t, x, y):
            f.write(",".join(repr(float(v)) for v in row) + "\n")
    out = os.path.join(work, f"frf_{nfft}")
    subprocess.run([mla, "ident", "frf", "--data", data, "--input", "force", "--output",
                    "velocity", "--fs", repr(fs), "--nfft", str(nfft), "--overlap", repr(overlap),
                    "--out", out], check=True, stdout=subprocess.PIPE)
    got = np.loadtxt(os.path.join(out, "frf.csv"), delimiter=",", skiprows=1)
    noverlap = int(math.floor(overlap * nfft))
    kw = dict(fs=fs, window="hann", nperseg=nfft, noverlap=noverlap, detrend="constant")
    f, pxy = sig.csd(x, y, **kw)
    _, pxx = sig.welch(x, **kw)
    _, cxy = sig.coherence(x, y, **kw)
    h = pxy / pxx
    f, h, cxy = f[1:], h[1:], cxy[1:]  # the tool starts above DC (the mean is removed)
    assert got.shape == (len(f), 4), (got.shape, len(f))
    assert np.max(np.abs(got[:, 0] - f) / f) < 1e-12, "frequencies"
    h_got = 10 ** (got[:, 1] / 20) * np.exp(1j * np.radians(got[:, 2]))
    eh = np.max(np.abs(h_got - h) / np.abs(h))
    ec = np.max(np.abs(got[:, 3] - cxy) / cxy)
    worst_h, worst_c = max(worst_h, eh), max(worst_c, ec)
    print(f"fs {fs} n {n} nfft {nfft} overlap {overlap}: |dH|/|H| {eh:.2e}, dC/C {ec:.2e}")
    assert eh < 1e-9 and ec < 1e-9, "differs from scipy"
print(f"frf_scipy_test: passed, worst relative error H1 {worst_h:.2e}, coherence {worst_c:.2e}")
