"""The seed 001 two-stage planetary reducer: natural frequencies, classes and
multiplicities, and seed Table 1's layout against the seed's FE frequencies
(``geardyn planetary modes`` and ``geardyn modes-compare``). Run:
    python examples/python/reducer_modes.py
"""
import geardyn

r = geardyn.planetary.modes(geardyn.example("reducer"))
print(f"{r.dofs} coordinates, formulation {r.formulation}")
print(" order      f [Hz]  class          multiplicity  strain in meshes")
for m in r.modes[:12]:
    print(f"{m.order:>6} {m.hz:>11.2f}  {m.kind:<14} {m.multiplicity:>12}  {m.strain_meshes:>15.3f}")

# The model's frequencies beside themselves shifted by 2 %: the rel_error column reads 0.02/1.02.
shifted = [1.02 * m.hz for m in r.modes[:6]]
c = geardyn.modes_compare(shifted, [m.hz for m in r.modes[:6]])
for row in c.rows:
    print(f"mode {row.order}: {row.reference_hz:9.2f} Hz vs {row.model_hz:9.2f} Hz, {100 * row.rel_error:.2f} %")
