"""A biaxial test stage by stage (as examples/c/biaxial.c): prints the
measurements at the end of each stage and the state hash, which is the one
`breccia run SCENARIO` prints. Usage: biaxial.py [SCENARIO.toml]"""
import sys

import breccia

sc = breccia.Scenario.load(sys.argv[1]) if len(sys.argv) > 1 else breccia.Scenario.paper(quick=True)
series, sigma3 = sc.tests()[0]
print(f"scenario {sc.info['name']}: {sc.info['tests']} tests; running series {series} at {sigma3 / 1e6:g} MPa")
with sc.test(0) as t:
    sc.close()
    while (st := t.protocol_status())["stage_name"] != "done":
        steps = t.run_stage()
        s = t.sample()
        print(f"{st['stage_name']:<10} {steps:7d} steps: axial strain {s['axial_strain']:.4f}, "
              f"sin(phi) {s['sin_phi_boundary']:.4f}, Z {s['z']:.3f}, bonds broken {s['bonds_broken_pct']:.2f} %")
    print(f"state_hash={t.state_hash_hex()}")
