"""A box of hexagons and one breakable slab settling under gravity: the same
scene as examples/c/box.c and capi/fortran/example_box.f90 (the three print the
same state hash). Run: BRECCIA_LIBRARY=build/lib/libbreccia.so \
    PYTHONPATH=capi/python python3 capi/python/examples/box.py [steps]"""
import sys

import breccia

steps = int(sys.argv[1]) if len(sys.argv) > 1 else 20000
with breccia.World(dt=2.0e-5, gravity=(0.0, -9.81), damp_t=10.0, seed=1) as w:
    rock = w.add_material()
    strength = w.add_bond_strength()
    w.add_box_walls(0.0, 0.0, 0.6, 0.6, rock)
    hexagon = [(0.05, 0.0), (0.025, 0.045), (-0.025, 0.045), (-0.05, 0.0), (-0.025, -0.045), (0.025, -0.045)]
    for r in range(3):
        for c in range(4):
            cx, cy = 0.1 + 0.13 * c, 0.046 + 0.092 * r
            w.add_polygon([(cx + x, cy + y) for x, y in hexagon], rock)
    slab = [(0.2, 0.33), (0.4, 0.33), (0.4, 0.43), (0.2, 0.43)]
    w.add_base_particle(slab, material=rock, bond_strength=strength, split="voronoi", pieces=4, seed=7)
    w.step(steps)
    n = w.counts
    print(f"bodies={n['bodies']} bonds={n['bonds']} contacts={n['contacts']} "
          f"wall_contacts={n['wall_contacts']} step={n['step']}")
    print(f"state_hash={w.state_hash_hex()}")
