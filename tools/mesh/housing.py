#!/usr/bin/env python3
"""Parametric Gmsh meshes for geardyn's finite-element housing models (issue 17).

Every mesh the Rust tests read is made here, by Gmsh itself (the `gmsh` package
from PyPI, version 4.15), never by hand-written meshing code.

Regenerate the committed test meshes (crates/geardyn/tests/data/) exactly with:

    python3 -m venv /tmp/venv && /tmp/venv/bin/pip install 'gmsh==4.15.*'
    /tmp/venv/bin/python tools/mesh/housing.py test-data

Other commands:

    # the representative two-stage reducer housing (see docs/models/housing.md)
    housing.py housing --size 0.03 --order 2 -o housing.msh
    # any STEP/IGES/BREP or .geo file, meshed the same way (physical groups come from
    # the .geo file; for a STEP file name them afterwards in the Gmsh GUI, or use a .geo
    # that merges the STEP and defines Physical Surface/Volume):
    housing.py mesh part.step --size 0.01 --order 2 -o part.msh
    # Gmsh's reference elements (node order and coordinates used by fem/shape.rs)
    housing.py reference-elements

All meshes are written as MSH 4.1 (ASCII unless --binary), with only the elements
of physical groups saved, lengths in metres. Gmsh runs single-threaded so the
output is reproducible.
"""
import argparse
import math
import os
import sys

import gmsh

DATA = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..",
                    "crates", "geardyn", "tests", "data")

# Cantilever (tests/it/fem.rs): L x b x h, clamped at x = 0. L/h = 50 keeps the
# shear and rotary-inertia corrections to Euler-Bernoulli below 0.5 % for the
# first two bending modes in each direction.
BEAM_L, BEAM_B, BEAM_H = 0.5, 0.02, 0.01
# Thin ring (in the xy-plane, axis z): mean radius R, radial thickness t, axial width w.
# t/R = 0.04 (thin), w = 3 t so that the out-of-plane modes sit above the in-plane ones.
RING_R, RING_T, RING_W = 0.1, 0.004, 0.012


def start():
    gmsh.initialize(["-noenv"])
    gmsh.option.setNumber("General.Terminal", 0)
    gmsh.option.setNumber("General.NumThreads", 1)
    gmsh.option.setNumber("Mesh.MshFileVersion", 4.1)
    gmsh.option.setNumber("Mesh.SaveAll", 0)
    gmsh.option.setNumber("Mesh.RandomSeed", 1)


def finish(path, order, incomplete=False, binary=False):
    if order == 2:
        gmsh.option.setNumber("Mesh.SecondOrderIncomplete", 1 if incomplete else 0)
        gmsh.model.mesh.setOrder(2)
    gmsh.option.setNumber("Mesh.Binary", 1 if binary else 0)
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    gmsh.write(path)
    nodes = len(gmsh.model.mesh.getNodes()[0])
    print(f"{path}: {nodes} nodes")
    gmsh.finalize()


def surfaces_in_box(x0, y0, z0, x1, y1, z1, dim=2):
    eps = 1e-6
    return [t for (_, t) in gmsh.model.getEntitiesInBoundingBox(
        x0 - eps, y0 - eps, z0 - eps, x1 + eps, y1 + eps, z1 + eps, dim)]


def beam(path, kind, divisions, order, binary=False):
    """Cantilever: kind 'tet' (unstructured, lc = h / divisions) or 'hex' (structured,
    `divisions` elements through the height h, square-ish elements)."""
    start()
    gmsh.model.add("beam")
    occ = gmsh.model.occ
    occ.addBox(0, 0, 0, BEAM_L, BEAM_B, BEAM_H)
    occ.synchronize()
    if kind == "hex":
        nz = divisions
        ny = int(round(nz * BEAM_B / BEAM_H))
        nx = int(round(nz * BEAM_L / BEAM_H / 2))  # elements 2:1 along the axis
        for (_, c) in gmsh.model.getEntities(1):
            bb = gmsh.model.getBoundingBox(1, c)
            ext = [bb[3] - bb[0], bb[4] - bb[1], bb[5] - bb[2]]
            axis = ext.index(max(ext))
            n = (nx, ny, nz)[axis]
            gmsh.model.mesh.setTransfiniteCurve(c, n + 1)
        for (_, s) in gmsh.model.getEntities(2):
            gmsh.model.mesh.setTransfiniteSurface(s)
            gmsh.model.mesh.setRecombine(2, s)
        gmsh.model.mesh.setTransfiniteVolume(1)
    else:
        lc = BEAM_H / divisions
        gmsh.option.setNumber("Mesh.MeshSizeMin", lc)
        gmsh.option.setNumber("Mesh.MeshSizeMax", lc)
    gmsh.model.addPhysicalGroup(3, [1], name="beam")
    gmsh.model.addPhysicalGroup(2, surfaces_in_box(0, 0, 0, 0, BEAM_B, BEAM_H), name="clamp")
    gmsh.model.addPhysicalGroup(2, surfaces_in_box(BEAM_L, 0, 0, BEAM_L, BEAM_B, BEAM_H), name="tip")
    gmsh.model.mesh.generate(3)
    finish(path, order, incomplete=(kind == "hex" and order == 2), binary=binary)


def ring(path, n_circ, n_rad, n_axial, order, incomplete=True):
    """Thin ring, structured hexahedra: n_circ around, n_rad through t, n_axial along w."""
    start()
    gmsh.model.add("ring")
    geo = gmsh.model.geo
    ri, ro = RING_R - RING_T / 2, RING_R + RING_T / 2
    c = geo.addPoint(0, 0, 0)
    inner = [geo.addPoint(ri * math.cos(k * math.pi / 2), ri * math.sin(k * math.pi / 2), 0) for k in range(4)]
    outer = [geo.addPoint(ro * math.cos(k * math.pi / 2), ro * math.sin(k * math.pi / 2), 0) for k in range(4)]
    arcs_i = [geo.addCircleArc(inner[k], c, inner[(k + 1) % 4]) for k in range(4)]
    arcs_o = [geo.addCircleArc(outer[k], c, outer[(k + 1) % 4]) for k in range(4)]
    radial = [geo.addLine(inner[k], outer[k]) for k in range(4)]
    surfaces = []
    for k in range(4):
        loop = geo.addCurveLoop([radial[k], arcs_o[k], -radial[(k + 1) % 4], -arcs_i[k]])
        surfaces.append(geo.addPlaneSurface([loop]))
    for a in arcs_i + arcs_o:
        geo.mesh.setTransfiniteCurve(a, n_circ // 4 + 1)
    for r in radial:
        geo.mesh.setTransfiniteCurve(r, n_rad + 1)
    for s in surfaces:
        geo.mesh.setTransfiniteSurface(s)
        geo.mesh.setRecombine(2, s)
    out = geo.extrude([(2, s) for s in surfaces], 0, 0, RING_W, numElements=[n_axial], recombine=True)
    geo.synchronize()
    vols = [t for (d, t) in out if d == 3]
    gmsh.model.addPhysicalGroup(3, vols, name="ring")
    gmsh.model.mesh.generate(3)
    finish(path, order, incomplete=incomplete)


def cube(path, kind, order):
    """Unit cube patch: unstructured tetrahedra, or all-hexahedra by Gmsh's subdivision
    of tetrahedra (irregular, distorted hexahedra: a demanding patch test)."""
    start()
    gmsh.model.add("cube")
    gmsh.model.occ.addBox(0, 0, 0, 1, 1, 1)
    gmsh.model.occ.synchronize()
    gmsh.option.setNumber("Mesh.MeshSizeMin", 0.5)
    gmsh.option.setNumber("Mesh.MeshSizeMax", 0.5)
    if kind.startswith("hex"):
        gmsh.option.setNumber("Mesh.SubdivisionAlgorithm", 2)
    gmsh.model.addPhysicalGroup(3, [1], name="cube")
    gmsh.model.addPhysicalGroup(2, [t for (_, t) in gmsh.model.getEntities(2)], name="boundary")
    gmsh.model.addPhysicalGroup(2, surfaces_in_box(0, 0, 0, 1, 1, 0), name="bottom")
    gmsh.model.mesh.generate(3)
    finish(path, order, incomplete=(kind == "hex20"))


# ---------------------------------------------------------------------------
# The representative reducer housing (seed 001; every dimension is stated and
# justified in docs/models/housing.md, section "Housing geometry").
# Axis along x (the seed's sensor X = axial), origin at the input end face.
HOUSING = dict(
    # Table 3 ring pitch diameters: m1 z_r1 = 5 x 92 = 460 mm, m2 z_r2 = 8 x 58 = 464 mm.
    # Ring root circles d + 2.5 m = 472.5 / 484 mm; the casing bore takes the rings
    # (bore radius 245 mm) and the outer radius is the 280 mm sensor radius of
    # scenarios/reducer.toml (docs/models/planetary.md).
    r_in=0.245, r_out=0.280,
    # Axial length: two ring stages (face widths 0.1 m and 0.13 m, about 20 m1 and
    # 16 m2) plus the diaphragm and end walls.
    length=0.42,
    wall=0.025,          # end walls and the middle diaphragm, 25 mm
    x_mid=0.19,          # diaphragm position (stage 1 | stage 2)
    flange_r=0.32, flange_t=0.03,   # bolting flanges at both ends
    seat_in_r=0.06, seat_out_r=0.09, seat_mid_r=0.075,  # bearing bores (radii)
    boss_r_in=0.10, boss_r_out=0.13, boss_r_mid=0.115,  # bosses around the bores
    boss_len=0.06,       # boss length (seat width 2 x 30 mm on the diaphragm)
    ribs=8, rib_t=0.02, rib_h=0.025,   # axial stiffening ribs on the casing
    foot_w=0.12, foot_l=0.36, foot_h=0.04, foot_y=0.2, base_z=-0.33,  # two feet
    sensor_x1=0.095, sensor_x2=0.305,  # points 4 and 5: mid-face of each ring stage
)


def housing(path, size, order, binary=False, cover=0.0):
    """The representative housing; `cover` > 0 adds bolted end covers of that thickness
    [m], bonded to the outside of both end walls (annuli from the boss radius to the
    flange radius, seed 001: "bolt connection ... between bearing seat and bearing end
    cover", contacts "bonded")."""
    p = HOUSING
    start()
    gmsh.model.add("housing")
    occ = gmsh.model.occ
    L = p["length"]
    shell = occ.addCylinder(0, 0, 0, L, 0, 0, p["r_out"])
    bore = occ.addCylinder(0, 0, 0, L, 0, 0, p["r_in"])
    body = occ.cut([(3, shell)], [(3, bore)])[0]
    parts = [body[0]]
    # End walls and diaphragm with bosses.
    for x0, r_seat, r_boss in ((0.0, p["seat_in_r"], p["boss_r_in"]),
                               (p["x_mid"] - p["wall"] / 2, p["seat_mid_r"], p["boss_r_mid"]),
                               (L - p["wall"], p["seat_out_r"], p["boss_r_out"])):
        plate = occ.addCylinder(x0, 0, 0, p["wall"], 0, 0, p["r_in"] + 0.001)
        parts.append((3, plate))
        bx = x0 + p["wall"] / 2 - p["boss_len"] / 2
        parts.append((3, occ.addCylinder(bx, 0, 0, p["boss_len"], 0, 0, r_boss)))
    # Flanges.
    parts.append((3, occ.addCylinder(0, 0, 0, p["flange_t"], 0, 0, p["flange_r"])))
    parts.append((3, occ.addCylinder(L - p["flange_t"], 0, 0, p["flange_t"], 0, 0, p["flange_r"])))
    if cover > 0:
        for x0, r_boss in ((-cover, p["boss_r_in"]), (L, p["boss_r_out"])):
            disk = occ.addCylinder(x0, 0, 0, cover, 0, 0, p["flange_r"])
            hole = occ.addCylinder(x0 - 0.001, 0, 0, cover + 0.002, 0, 0, r_boss)
            ring, _ = occ.cut([(3, disk)], [(3, hole)])
            parts.extend(ring)
    # Ribs (boxes rotated about the axis), off the feet directions.
    for k in range(p["ribs"]):
        a = 2 * math.pi * (k + 0.5) / p["ribs"]
        rib = occ.addBox(p["flange_t"], -p["rib_t"] / 2, p["r_out"] - 0.005,
                         L - 2 * p["flange_t"], p["rib_t"], p["rib_h"] + 0.005)
        occ.rotate([(3, rib)], 0, 0, 0, 1, 0, 0, a)
        parts.append((3, rib))
    # Feet: blocks from the base plane up into the casing.
    feet = []
    for y in (-p["foot_y"], p["foot_y"]):
        top = -math.sqrt(p["r_out"] ** 2 - y ** 2) + 0.02
        foot = occ.addBox((L - p["foot_l"]) / 2, y - p["foot_w"] / 2, p["base_z"],
                          p["foot_l"], p["foot_w"], top - p["base_z"])
        parts.append((3, foot))
        feet.append(foot)
    fused, _ = occ.fuse([parts[0]], parts[1:])
    # Bearing bores through the walls.
    cuts = []
    for x0, r_seat in ((0.0, p["seat_in_r"]), (p["x_mid"] - p["wall"] / 2, p["seat_mid_r"]),
                       (L - p["wall"], p["seat_out_r"])):
        bx = x0 + p["wall"] / 2 - p["boss_len"] / 2
        cuts.append((3, occ.addCylinder(bx - 0.001, 0, 0, p["boss_len"] + 0.002, 0, 0, r_seat)))
    solid, _ = occ.cut(fused, cuts)
    # Split the diaphragm bore in two seats (stage 1 side | stage 2 side), and imprint
    # the sensor points on the casing top.
    # (a plane x = x_mid larger than the housing splits it into a stage-1 and a
    # stage-2 volume; the parts of the disk outside the solid are removed below)
    cutter = occ.addDisk(p["x_mid"], 0, 0, 0.6, 0.6, zAxis=[1, 0, 0], xAxis=[0, 1, 0])
    pts = [occ.addPoint(p["sensor_x1"], 0, p["r_out"]), occ.addPoint(p["sensor_x2"], 0, p["r_out"])]
    out, _ = occ.fragment(solid, [(2, cutter)] + [(0, t) for t in pts])
    occ.synchronize()
    # Remove the cutter leftovers outside the solid (surfaces not bounding a volume).
    vols = [t for (d, t) in gmsh.model.getEntities(3)]
    bounding = set()
    for v in vols:
        for (_, s) in gmsh.model.getBoundary([(3, v)], oriented=False):
            bounding.add(s)
    stray = [(2, s) for (_, s) in gmsh.model.getEntities(2) if s not in bounding]
    if stray:
        gmsh.model.removeEntities(stray, recursive=True)
    gmsh.model.addPhysicalGroup(3, vols, name="housing")

    def cyl_faces(x0, x1, r):
        out = []
        for (_, s) in gmsh.model.getEntities(2):
            bb = gmsh.model.getBoundingBox(2, s)
            if bb[0] >= x0 - 1e-4 and bb[3] <= x1 + 1e-4 and abs(bb[5] - r) < 1e-4 and abs(bb[2] + r) < 1e-4 \
                    and abs(bb[4] - r) < 1e-4:
                out.append(s)
        return out

    bl = p["boss_len"]
    xm = p["x_mid"]
    xin = p["wall"] / 2
    xout = L - p["wall"] / 2
    gmsh.model.addPhysicalGroup(2, cyl_faces(xin - bl / 2, xin + bl / 2, p["seat_in_r"]), name="seat_in")
    gmsh.model.addPhysicalGroup(2, cyl_faces(xm - bl / 2, xm, p["seat_mid_r"]), name="seat_mid_1")
    gmsh.model.addPhysicalGroup(2, cyl_faces(xm, xm + bl / 2, p["seat_mid_r"]), name="seat_mid_2")
    gmsh.model.addPhysicalGroup(2, cyl_faces(xout - bl / 2, xout + bl / 2, p["seat_out_r"]), name="seat_out")
    # Ring seats: the casing bore of each ring stage, between an end wall and the diaphragm
    # (the rings are pressed into it: "the housing (gear ring) is fixed"); the ring mount of
    # the coupled gear-housing model ties each ring to one of these (docs/models/housing.md).
    w = p["wall"]
    gmsh.model.addPhysicalGroup(2, cyl_faces(w, xm - w / 2, p["r_in"]), name="ring_seat_1")
    gmsh.model.addPhysicalGroup(2, cyl_faces(xm + w / 2, L - w, p["r_in"]), name="ring_seat_2")
    base = surfaces_in_box(-1, -1, p["base_z"], 1, 1, p["base_z"])
    gmsh.model.addPhysicalGroup(2, base, name="feet")
    for name, x in (("sensor_4", p["sensor_x1"]), ("sensor_5", p["sensor_x2"])):
        tags = [t for (_, t) in gmsh.model.getEntitiesInBoundingBox(
            x - 1e-6, -1e-6, p["r_out"] - 1e-6, x + 1e-6, 1e-6, p["r_out"] + 1e-6, 0)]
        gmsh.model.addPhysicalGroup(0, tags, name=name)
    gmsh.option.setNumber("Mesh.MeshSizeMin", size / 3)
    gmsh.option.setNumber("Mesh.MeshSizeMax", size)
    gmsh.option.setNumber("Mesh.MeshSizeFromCurvature", 12)
    gmsh.model.mesh.generate(3)
    finish(path, order, binary=binary)


def mesh_file(src, path, size, order, binary=False):
    start()
    gmsh.open(src)
    gmsh.option.setNumber("Mesh.MeshSizeMax", size)
    gmsh.model.mesh.generate(3)
    finish(path, order, binary=binary)


def reference_elements():
    start()
    for t in (4, 11, 5, 17, 12, 2, 9, 3, 16, 10):
        name, dim, order, nn, coords, _ = gmsh.model.mesh.getElementProperties(t)
        pts = [tuple(round(float(c), 6) for c in coords[dim * i:dim * (i + 1)]) for i in range(nn)]
        print(f"{t:3d} {name:16s} {pts}")
    gmsh.finalize()


def test_data():
    d = DATA
    # Cantilever: three refinements of quadratic tetrahedra, and hexahedra.
    for k, div in enumerate((1, 2, 3)):
        beam(os.path.join(d, f"beam_tet10_{k + 1}.msh"), "tet", div, 2)
    beam(os.path.join(d, "beam_hex20.msh"), "hex", 2, 2)
    # The same coarse mesh in ASCII and binary (reader test), and a small model for
    # Lanczos against the dense solver.
    beam(os.path.join(d, "beam_tet4_ascii.msh"), "tet", 1, 1)
    beam(os.path.join(d, "beam_tet4_binary.msh"), "tet", 1, 1, binary=True)
    # Thin ring, quadratic serendipity hexahedra.
    ring(os.path.join(d, "ring_hex20.msh"), 96, 1, 2, 2)
    # Patch-test cubes, one per element type.
    cube(os.path.join(d, "cube_tet4.msh"), "tet", 1)
    cube(os.path.join(d, "cube_tet10.msh"), "tet", 2)
    cube(os.path.join(d, "cube_hex8.msh"), "hex", 1)
    cube(os.path.join(d, "cube_hex20.msh"), "hex20", 2)
    cube(os.path.join(d, "cube_hex27.msh"), "hex", 2)
    # A coarse housing for the scenario example and the reduction tests.
    housing(os.path.join(d, "housing_coarse.msh"), 0.05, 1)
    # The same geometry on quadratic tetrahedra for the seed 001 reproduction
    # (scenarios/housing-tet10.toml; binary to keep the file small).
    housing(os.path.join(d, "housing_tet10.msh"), 0.05, 2, binary=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = ap.add_subparsers(dest="cmd", required=True)
    sub.add_parser("test-data")
    sub.add_parser("reference-elements")
    h = sub.add_parser("housing")
    h.add_argument("--size", type=float, default=0.03, help="largest element size [m]")
    h.add_argument("--order", type=int, default=2, choices=(1, 2))
    h.add_argument("--binary", action="store_true")
    h.add_argument("--cover", type=float, default=0.0,
                   help="bolted end covers of this thickness [m] on both end walls (0: none)")
    h.add_argument("-o", required=True)
    m = sub.add_parser("mesh")
    m.add_argument("source")
    m.add_argument("--size", type=float, required=True, help="largest element size, in the file's unit")
    m.add_argument("--order", type=int, default=2, choices=(1, 2))
    m.add_argument("--binary", action="store_true")
    m.add_argument("-o", required=True)
    a = ap.parse_args()
    if a.cmd == "test-data":
        test_data()
    elif a.cmd == "reference-elements":
        reference_elements()
    elif a.cmd == "housing":
        housing(a.o, a.size, a.order, a.binary, a.cover)
    else:
        mesh_file(a.source, a.o, a.size, a.order, a.binary)


if __name__ == "__main__":
    sys.exit(main())
