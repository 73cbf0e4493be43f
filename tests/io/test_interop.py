#!/usr/bin/env python3
"""Other tools read granular's files: h5dump and h5py (the H5MD layout), ASE (extended XYZ)
and LAMMPS itself (the exported data file). Usage: test_interop.py GRANULAR_BINARY WORKDIR"""
import os
import subprocess
import sys

import h5py
import numpy as np

granular, work = sys.argv[1], sys.argv[2]
os.makedirs(work, exist_ok=True)
cfg = os.path.join(work, "interop.toml")
with open(cfg, "w") as f:
    f.write("""[system]
N = 200
phi = 0.83
seed = 3
[contact]
mu = 0.5
[protocol]
shear_rate = 1e-2
steps = 400
warmup_strain = 0
[output]
series_interval = 20
snapshot_interval = 200
""")
h5 = os.path.join(work, "interop.h5")
subprocess.run([granular, "run", cfg, "-o", h5, "--overwrite", "--quiet"], check=True)

# h5dump must parse the whole file.
subprocess.run(["h5dump", "-H", h5], check=True, stdout=subprocess.DEVNULL)

with h5py.File(h5, "r") as f:
    assert list(f["h5md"].attrs["version"]) == [1, 1]
    assert "lees_edwards" in f["h5md/modules"]
    box = f["particles/all/box"]
    assert box.attrs["dimension"] == 2
    L = box["edges"][0]
    pos = f["particles/all/position/value"]
    vel = f["particles/all/velocity/value"]
    assert pos.shape == (3, 200, 2), pos.shape  # steps 0, 200, 400
    assert vel.attrs["frame"] in (b"lab", "lab")
    assert pos.attrs["unit"] in (b"sigma_0", "sigma_0")
    assert np.all(pos[-1] >= 0) and np.all(pos[-1] < L)
    offset = f["particles/all/lees_edwards/offset/value"][-1]
    strain = f["particles/all/lees_edwards/strain/value"][-1]
    assert abs(((strain * L) % L) - offset) < 1e-9 * L, (strain, offset)
    S = f["observables/shear_stress/value"][:]
    assert S.shape == (21,)
    assert f["observables/shear_stress/value"].attrs["unit"] in (b"k_n/sigma_0", "k_n/sigma_0")
    cfg_text = f["parameters/config"][()]
    cfg_text = cfg_text.decode() if isinstance(cfg_text, bytes) else cfg_text
    assert "mu = 0.5" in cfg_text
    assert f["parameters/provenance"].attrs["git_commit"]
    assert f["summary"].attrs["completed"] == 1
    ids = f["particles/all/id"][:]
    assert np.array_equal(ids, np.arange(200))
    last = pos[-1].copy()
    lastv = vel[-1].copy()

# ASE reads the extended XYZ export with the same positions and velocities.
import ase.io

xyz = os.path.join(work, "interop.xyz")
subprocess.run([granular, "export", h5, "--format", "extxyz", "-o", xyz], check=True, stdout=subprocess.DEVNULL)
atoms = ase.io.read(xyz)
assert len(atoms) == 200
assert np.abs(atoms.positions[:, :2] - last).max() == 0.0
assert np.abs(atoms.arrays["velo"][:, :2] - lastv).max() == 0.0
cell = atoms.cell.array
assert abs(cell[0, 0] - L) < 1e-12 and abs(cell[1, 1] - L) < 1e-12

# LAMMPS reads the data file (atom_style sphere, Lees-Edwards offset as xy tilt): the positions
# it holds are ours up to a periodic image of the tilted cell.
data = os.path.join(work, "interop.data")
subprocess.run([granular, "export", h5, "--format", "lammps-data", "-o", data], check=True, stdout=subprocess.DEVNULL)
dump = os.path.join(work, "interop.dump")
script = os.path.join(work, "interop.lmp")
with open(script, "w") as f:
    f.write(f"""dimension 2
units lj
atom_style sphere
boundary p p p
read_data {data}
write_dump all custom {dump} id x y vx vy radius modify sort id format float %.17g
""")
subprocess.run(["lmp", "-in", script, "-log", "none", "-screen", "none"], check=True, cwd=work)
rows = np.loadtxt(dump, skiprows=9)
assert rows.shape == (200, 6)
tilt = offset if offset < 0.5 * L else offset - L
d = rows[:, 1:3] - last
# Remove whole periodic images: y by L (with the tilt), then x by L.
ny = np.round(d[:, 1] / L)
d[:, 1] -= ny * L
d[:, 0] -= ny * tilt
d[:, 0] -= np.round(d[:, 0] / L) * L
assert np.abs(d).max() < 1e-9, np.abs(d).max()
assert np.abs(rows[:, 3:5] - lastv).max() < 1e-12
print("interop: h5dump, h5py, ASE and LAMMPS read the files consistently")
