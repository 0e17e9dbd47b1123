"""The spur pair's frequency response up and down (Kahraman & Singh 1990
Fig. 6): the backlash softens the mesh and the branches jump. Saves
sweep.png with matplotlib's Agg backend (no display needed). Run:
    python examples/python/sweep_plot.py
"""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

import geardyn  # noqa: E402
import geardyn.plot as gp  # noqa: E402

s = geardyn.example("spur-pair").with_overrides({"sweep.points": 31, "mesh.half_backlash_um": 20.0})
r = geardyn.spur_pair.sweep(s)
fig, ax = plt.subplots(figsize=(7, 4))
gp.frequency_response(r, scale=1e6, unit="µm", ax=ax)
ax.set_title(f"Spur pair, b = 20 µm: {len(r.jumps)} jump(s)")
fig.tight_layout()
fig.savefig("sweep.png", dpi=120)
print(f"sweep.png: {len(r.points)} points, jumps at", [round(j.from_frequency_ratio, 3) for j in r.jumps])
