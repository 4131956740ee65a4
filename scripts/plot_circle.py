"""Area change of the circle against time for both schemes (paper Fig. 2, right)."""
import csv
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

out = Path(sys.argv[1])
fig, ax = plt.subplots(figsize=(6, 4))
rows = []
for scheme, style in [("typical", "r-"), ("volume_conserved", "b-")]:
    with open(out / f"circle_{scheme}.csv") as f:
        data = list(csv.DictReader(f))
    tkey = next(k for k in data[0] if k.startswith("t "))
    vkey = next(k for k in data[0] if k.startswith("volume_change"))
    t = [float(r[tkey]) for r in data]
    v = [100 * float(r[vkey]) for r in data]
    ax.plot(t, v, style, label=scheme)
    for when in (0.5, 1.0, 1.5, 2.0):
        i = min(range(len(t)), key=lambda k: abs(t[k] - when))
        rows.append((scheme, t[i], v[i]))
ax.axhline(-32, color="gray", ls="--", lw=0.8, label="paper: about -32% (typical)")
ax.set_xlabel("t [s]")
ax.set_ylabel("area change [%]")
ax.set_title("circle, 128x128, dt = 1e-4, kappa_c = 50")
ax.legend()
fig.tight_layout()
fig.savefig(out / "circle_area.png", dpi=120)
with open(out / "circle_area.md", "w") as f:
    f.write("| scheme | t [s] | area change [%] |\n|---|---:|---:|\n")
    for scheme, t, v in rows:
        f.write(f"| {scheme} | {t:.2f} | {v:.2f} |\n")
print((out / "circle_area.md").read_text())
