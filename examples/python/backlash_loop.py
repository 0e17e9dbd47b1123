"""A parameter loop over the half backlash of the spur pair, into a pandas table.

A lightly loaded pair (10 N·m) near resonance (12 000 rpm: mesh frequency
0.8 of the natural frequency) loses contact; for each half backlash b [µm]
the time response gives the dynamic factor F_max/F_m, the AC RMS of the DTE
and the fraction of time off the drive flank. Run:
    python examples/python/backlash_loop.py
"""
import pandas as pd

import geardyn

base = geardyn.example("spur-pair").with_overrides(
    {"run.duration": 0.02, "run.steady_state_from": 0.01, "load.pinion_torque": 10.0, "load.speed_rpm": 12000.0}
)
rows = []
for b_um in [0.0, 2.5, 5.0, 10.0, 20.0, 40.0]:
    r = geardyn.spur_pair.time(base, {"mesh.half_backlash_um": b_um})
    rows.append(
        {
            "half_backlash_um": b_um,
            "dynamic_factor": r.dynamic_factor,
            "dte_rms_ac_um": r.dte_rms_ac * 1e6,
            "contact_loss_fraction": r.contact_loss_fraction,
        }
    )
table = pd.DataFrame(rows)
print(table.to_string(index=False))
assert (table["dynamic_factor"] >= 1.0).all()  # F_max can never be below the mean force
