"""The pulsatile source's shape w(theta), theta = beat phase in [0, 1): a synthetic
aortic pressure (not a measured record) made of textbook features, reduced to its
first 8 Fourier harmonics, normalized to mean 0 and max - min = 1. Prints the
coefficients that crates/windkessel/src/source.rs holds, and with --plot writes
docs/coupling/aortic_waveform.png.

The shape, in mmHg over one beat (0.833 s at 72 beats/min): 80 at the start of
systole; a systolic lobe 80 + 42 sin(pi theta / 0.42) peaking at 122 near
theta = 0.21 (ejection over the first ~35% of the beat, cf. Guyton & Hall's aortic
pressure curve: 120/80 mmHg, systole ~0.3 s of a 0.8 s beat); the dicrotic notch
at aortic valve closure (theta = 0.35, a 4 mmHg dip); then diastolic run-off,
an exponential decay with time constant 0.3 beats (the Windkessel's R C)
back to 80 at the end of the beat.

    .venv/bin/python scripts/examples/aortic_waveform.py [--plot]
"""
import sys

import numpy as np

N_HARMONICS = 8


def shape_mmhg(theta):
    theta = np.asarray(theta) % 1.0
    ts, tau = 0.35, 0.3
    systole = 80 + 42 * np.sin(np.pi * theta / 0.42)
    p_end = 80 + 42 * np.sin(np.pi * ts / 0.42)
    decay = (np.exp(-(theta - ts) / tau) - np.exp(-(1 - ts) / tau)) / (1 - np.exp(-(1 - ts) / tau))
    diastole = 80 + (p_end - 80) * decay
    p = np.where(theta < ts, systole, diastole)
    return p - 4 * np.exp(-(((theta - ts) / 0.015) ** 2))


def harmonics(n=N_HARMONICS, samples=4096):
    theta = np.arange(samples) / samples
    p = shape_mmhg(theta)
    c = np.fft.rfft(p) / samples
    a = 2 * c.real[1 : n + 1]  # cos coefficients
    b = -2 * c.imag[1 : n + 1]  # sin coefficients
    w = sum(a[k] * np.cos(2 * np.pi * (k + 1) * theta) + b[k] * np.sin(2 * np.pi * (k + 1) * theta) for k in range(n))
    span = w.max() - w.min()
    return a / span, b / span, p.mean(), p.max() - p.min()


def main():
    a, b, mean, pulse = harmonics()
    print(f"// shape mean {mean:.2f} mmHg, max - min {pulse:.2f} mmHg; coefficients of w (max - min of the 8-harmonic sum = 1)")
    print("pub const COS: [f64; 8] = [" + ", ".join(f"{x:.6e}" for x in a) + "];")
    print("pub const SIN: [f64; 8] = [" + ", ".join(f"{x:.6e}" for x in b) + "];")
    if "--plot" in sys.argv:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        theta = np.linspace(0, 1, 1000)
        w = sum(a[k] * np.cos(2 * np.pi * (k + 1) * theta) + b[k] * np.sin(2 * np.pi * (k + 1) * theta) for k in range(8))
        fig, ax = plt.subplots(figsize=(6, 3))
        ax.plot(theta, shape_mmhg(theta), "k", lw=1, label="synthetic shape")
        ax.plot(theta, mean + 40 * w, "r", label="8 harmonics, 93 + 40 w (mmHg)")
        ax.set_xlabel("beat phase")
        ax.set_ylabel("mmHg")
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig("docs/coupling/aortic_waveform.png", dpi=110)


if __name__ == "__main__":
    main()
