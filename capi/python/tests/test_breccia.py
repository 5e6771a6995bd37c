"""Tests of the Python binding (run by ctest with Debian's /usr/bin/python3
and python3-numpy): the library check, every wrapper, errors as exceptions
with the library's message, numpy arrays, checkpoints, records, protocol."""
import os
import sys
import tempfile
import unittest

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
import breccia  # noqa: E402

SQUARE = [(0.0, 0.0), (0.1, 0.0), (0.1, 0.1), (0.0, 0.1)]
TINY = """
name = "tiny"
[campaign]
series = ["B"]
sigma3_mpa = [1.0]
[generation]
count = 10
seed = 2
[compaction]
min_steps = 100
max_steps = 300
[shear]
strain_rate = 1.0
final_strain = 0.005
"""


def small_world(**cfg):
    cfg.setdefault("dt", 1e-5)
    cfg.setdefault("gravity", (0.0, -9.81))
    w = breccia.World(**cfg)
    w.add_material()
    w.add_bond_strength()
    w.add_box_walls(-1, -1, 1, 1)
    w.add_polygon(SQUARE)
    w.add_polygon([(x + 0.2, y) for x, y in SQUARE])
    w.add_base_particle([(2 * x - 0.5, 2 * y + 0.3) for x, y in SQUARE], pieces=3, seed=4)
    return w


class Library(unittest.TestCase):
    def test_versions(self):
        self.assertEqual(breccia.abi_version(), breccia.ABI_VERSION)
        self.assertRegex(breccia.version(), r"^\d+\.\d+\.\d+")
        info = breccia.build_info()
        self.assertEqual(info["abi_version"], breccia.ABI_VERSION)
        self.assertEqual(info["deterministic"], 1)
        self.assertTrue(info["compiler"])
        self.assertEqual(breccia.status_name(3), "BRC_BUFFER_TOO_SMALL")


class Errors(unittest.TestCase):
    def test_stale_handles(self):
        import ctypes
        from breccia import _proto as P
        from breccia._lib import lib
        a = small_world()
        stale = ctypes.c_void_p(a._h.value)
        a.close()
        b = small_world()  # may take a's memory: the old handle stays dead
        self.assertTrue(b.valid)
        self.assertFalse(a.valid)
        self.assertEqual(lib.brc_world_is_valid(stale), 0)
        self.assertEqual(lib.brc_world_destroy(stale), 4)  # BRC_INVALID_HANDLE
        b.close()
        d = P.WorldDef()
        lib.brc_world_def_default(ctypes.byref(d))
        out = ctypes.c_void_p()
        self.assertEqual(lib.brc_world_create_abi(P.ABI_VERSION + 1, ctypes.byref(d), ctypes.byref(out)), 1)
        self.assertIn(b"ABI mismatch", lib.brc_last_error_message())
        self.assertFalse(out.value)

    def test_messages_and_types(self):
        with small_world() as w:
            with self.assertRaises(breccia.InvalidArgument) as e:
                w.add_polygon([(0, 0), (0, 1), (1, 1), (1, 0)])  # clockwise
            self.assertIn("brc_world_add_polygon", str(e.exception))
            self.assertEqual(e.exception.status, breccia.constants.INVALID_ARGUMENT)
            with self.assertRaises(breccia.OutOfRange):
                w.add_polygon(SQUARE, material=5)
            with self.assertRaises(ValueError):  # InvalidArgument is a ValueError
                w.add_material(density=float("nan"))
            with self.assertRaises(breccia.InvalidArgument):
                w.step(-1)
            with self.assertRaises(IndexError):
                w.set_wall(17, "stress", 0.0, 1e5)
            with self.assertRaises(breccia.InvalidArgument):
                w.set_positions(x=[np.inf], first=0)
            with self.assertRaises(breccia.OutOfRange):
                w.break_events(first=99)
            with self.assertRaises(breccia.FileError):
                w.load_checkpoint("/nonexistent-dir/x.brc")
            with self.assertRaises(breccia.StateError):
                w.protocol_status()
            with self.assertRaises(breccia.InvalidArgument):
                w.set_config(dt=-1.0)
            with self.assertRaises(breccia.StateError):
                w.set_config(dt=1.0)
                w.step(1)
        with self.assertRaises(breccia.InvalidArgument):
            breccia.World(threads=0)
        with self.assertRaises(breccia.InvalidArgument):
            breccia.Scenario.from_string("[generation]\nbogus = 1\n")

    def test_closed_handle(self):
        w = small_world()
        h = w.handle
        w.close()
        w.close()  # idempotent
        with self.assertRaises(breccia.InvalidHandle):
            breccia._lib.call("brc_world_step", h, 1)


class State(unittest.TestCase):
    def test_arrays(self):
        with small_world() as w:
            w.step(20)
            n = w.counts
            self.assertEqual(n["step"], 20)
            b = w.bodies()
            self.assertEqual(set(b), {"x", "y", "angle", "vx", "vy", "omega", "fx", "fy", "torque"})
            self.assertEqual(b["x"].shape, (n["bodies"],))
            self.assertEqual(b["x"].dtype, np.float64)
            self.assertAlmostEqual(b["x"][0], 0.05, places=3)
            self.assertLess(b["vy"][0], 0.0)  # falling
            p = w.body_properties()
            self.assertAlmostEqual(p["mass"][0], 2500 * 0.01)
            self.assertEqual(p["base"][0], 0)
            xy, off = w.vertices()
            self.assertEqual(off[-1], xy.shape[0])
            polys = w.polygons()
            self.assertEqual(len(polys), n["bodies"])
            self.assertEqual(polys[0].shape, (4, 2))
            bonds = w.bonds()
            self.assertEqual(bonds["i"].shape, (n["bonds"],))
            self.assertTrue(np.all(bonds["mode"] == 0))
            walls = w.walls()
            self.assertEqual(len(walls), 4)
            self.assertEqual(walls["normal_y"][0], 1.0)
            labels, count = w.fragments()
            self.assertEqual(count, 3)
            self.assertEqual(labels.shape, (n["bodies"],))
            self.assertEqual(len(w.contacts()["i"]), n["contacts"])
            self.assertEqual(len(w.wall_contacts()["wall"]), n["wall_contacts"])
            self.assertEqual(len(w.break_events()), 0)
            self.assertEqual(w.state_hash_hex(), f"{w.state_hash():016x}")
            self.assertGreater(w.check_time_step()["dt_critical"], 1e-5)
            self.assertGreaterEqual(w.step_stats["candidate_pairs"], 0)

    def test_setters_and_config(self):
        with small_world() as w:
            w.set_positions(x=[0.3, 0.5], angle=[0.1, 0.2])
            w.set_velocities(vx=[1.0], first=1)
            b = w.bodies()
            self.assertEqual(b["x"][1], 0.5)
            self.assertEqual(b["angle"][0], 0.1)
            self.assertEqual(b["vx"][1], 1.0)
            w.set_config(threads=2, damp_t=3.0, simd="scalar")
            c = w.config
            self.assertEqual((c["threads"], c["damp_t"], c["simd"]), (2, 3.0, breccia.constants.SIMD_SCALAR))
            w.set_wall(2, "stress", 0.0, 1e5)
            w.set_wall_servo(2, 0.2, 0.5, 0.1)
            self.assertEqual(w.walls()["mode"][2], breccia.constants.WALL_STRESS)

    def test_threads_do_not_change_bits(self):
        with small_world(threads=1) as a, small_world(threads=3) as b:
            a.step(50)
            b.step(50)
            self.assertEqual(a.state_hash(), b.state_hash())

    def test_parts(self):
        with small_world() as w:
            r = w.add_base_particle_parts([[(0.5, 0.5), (0.6, 0.5), (0.6, 0.6), (0.5, 0.6)],
                                           [(0.6, 0.5), (0.7, 0.5), (0.7, 0.6), (0.6, 0.6)]])
            self.assertEqual(len(r), 2)
            self.assertEqual(w.add_bond(0, 1, (0.1, 0.0), (0.1, 0.1), 1e7, 1e7), w.counts["bonds"] - 1)


class Files(unittest.TestCase):
    def test_checkpoint_roundtrip(self):
        with tempfile.TemporaryDirectory() as d, small_world() as w, small_world() as v:
            w.step(10)
            path = os.path.join(d, "a.brc")
            w.save_checkpoint(path)
            h = w.state_hash()
            v.load_checkpoint(path)
            self.assertEqual(v.state_hash(), h)
            image = w.checkpoint_bytes()
            w.step(5)
            w.load_checkpoint_bytes(image)
            self.assertEqual(w.state_hash(), h)
            with self.assertRaises(breccia.FileError):
                w.load_checkpoint_bytes(image[:-3])
            self.assertEqual(w.state_hash(), h)

    def test_record_replay(self):
        with tempfile.TemporaryDirectory() as d, small_world() as w:
            path = os.path.join(d, "run.brr")
            w.record_start(path, hash_every=5, checkpoint_every=20)
            self.assertTrue(w.recording)
            w.step(7)
            w.set_velocities(vx=[0.3])
            w.step(30)
            w.record_stop()
            self.assertFalse(w.recording)
            r = breccia.replay(path)
            self.assertEqual(r["identical"], 1)
            self.assertGreaterEqual(r["hashes_checked"], 7)
            self.assertIn("bit-identical", r["summary"])
            with self.assertRaises(breccia.FileError):
                breccia.replay(os.path.join(d, "none.brr"))


class Protocol(unittest.TestCase):
    def test_stages(self):
        with breccia.Scenario.from_string(TINY) as sc:
            self.assertEqual(sc.info["name"], "tiny")
            self.assertEqual(sc.tests(), [("B", 1.0e6)])
            t = sc.test(0)
        with t:
            self.assertEqual(t.protocol_status()["stage_name"], "compaction")
            t.run_stage()
            self.assertEqual(t.protocol_status()["stage_name"], "shear")
            t.run_stage()
            st = t.protocol_status()
            self.assertEqual(st["stage_name"], "done")
            s = t.sample()
            self.assertGreater(s["step"], 0)
            self.assertGreaterEqual(s["axial_strain"], 0.005)
            header = breccia.sample_csv_header().split(",")
            row = t.sample_csv().split(",")
            self.assertEqual(len(header), len(row))
            self.assertEqual(int(row[0]), s["step"])
            # One vocabulary: sample()'s keys are curves.csv's header, in order,
            # and each value is the row's (which prints 6 to 9 significant digits).
            self.assertEqual(list(s.keys()), header)
            for name, cell in zip(header, row):
                self.assertAlmostEqual(float(cell), float(s[name]), delta=1e-5 * abs(float(cell)) + 1e-300,
                                       msg=name)
            # A protocol world is recorded like the CLI's --record.
            with tempfile.TemporaryDirectory() as d:
                t.record_start(os.path.join(d, "x.brr"))
                self.assertTrue(t.recording)
                with self.assertRaises(breccia.StateError):
                    t.record_start(os.path.join(d, "y.brr"))  # already recording
                t.record_stop()
                self.assertFalse(t.recording)

    def test_paper(self):
        with breccia.Scenario.paper(quick=True) as sc:
            self.assertEqual(len(sc.tests()), 12)


# Two sizes of two small grains of 6 bonded cells (docs/scenario.md, [crush]).
CRUSH = """
name = "tiny-crush"
test = "crush"
[crush]
diameters_m = [0.05, 0.1]
grains = 2
[material]
kn = 2.0e8
ks = 2.0e8
[series.B]
subparticles = [6, 6]
lambda = 1.0
sigma_t_mpa = 3.5
sigma_c_mpa = 35.0
cohesion_mpa = 7.5
"""


class CrushTests(unittest.TestCase):
    def test_one_crush_and_its_curve(self):
        with breccia.Scenario.from_string(CRUSH) as sc:
            self.assertEqual(sc.info["tests"], 4)
            d = sc.crush_def(3)
            self.assertEqual((d["size_index"], d["grain_index"], d["diameter"], d["series"]), (1, 1, 0.1, "B"))
            with sc.crush(3) as w:
                n = w.run_stage()
                st = w.crush_status()
                self.assertEqual(st["done"], 1)
                self.assertEqual(st["steps"], n)
                self.assertIn(st["end"], ("force_drop", "split", "max_displacement"))
                u, f = w.crush_curve()
                self.assertEqual(u.shape, f.shape)
                self.assertGreater(len(f), 10)
                # The curve starts at the first touch and closes steadily.
                self.assertEqual(u[0], 0.0)
                self.assertTrue(np.all(np.diff(u) >= 0.0))
                self.assertEqual(u[-1], st["displacement"])
                # The peak is tracked every step, the curve sampled: its
                # largest point is the peak or just below it, before the end.
                self.assertLessEqual(f.max(), st["peak_force"])
                self.assertGreaterEqual(f.max(), 0.98 * st["peak_force"])
                self.assertLess(int(np.argmax(f)), len(f) - 1)
                # sigma = F / d, per unit thickness.
                self.assertEqual(st["peak_stress"], st["peak_force"] / 0.1)
                self.assertGreater(st["peak_stress"], 0.0)
                # A bond broke before or at the peak's end; the fragments tile the grain.
                self.assertGreaterEqual(st["first_break_step"], 0)
                self.assertGreaterEqual(st["breaks_tension"] + st["breaks_compression"] + st["breaks_shear"], 1)
                area, diam = w.fragment_sizes()
                self.assertEqual(len(area), st["fragments"])
                self.assertAlmostEqual(np.sqrt(4.0 * area.sum() / np.pi), 0.1, places=9)
                np.testing.assert_allclose(diam, np.sqrt(4.0 * area / np.pi))
                # Its checkpoint resumes as a crush, in any handle.
                image = w.checkpoint_bytes()
                with breccia.World() as other:
                    other.load_checkpoint_bytes(image)
                    self.assertEqual(other.crush_status()["peak_force"], st["peak_force"])
                    self.assertEqual(other.state_hash(), w.state_hash())

    def test_bad_crush_defs_are_refused(self):
        with breccia.Scenario.from_string(CRUSH) as sc:
            with self.assertRaises(breccia.InvalidArgument) as e:
                sc.crush(0, diameter=float("nan"))
            self.assertIn("def.diameter", str(e.exception))
            with self.assertRaises(breccia.InvalidArgument) as e:
                sc.crush(0, series="A")
            self.assertIn("breakage must be on", str(e.exception))
            with self.assertRaises(breccia.OutOfRange):
                sc.crush(4)
            with self.assertRaises(TypeError):
                sc.crush(0, speed=1.0)
        with breccia.Scenario.paper(quick=True) as sc:
            with self.assertRaises(breccia.StateError):
                sc.crush_def(0)  # a biaxial scenario has no crush units
            with small_world() as w:
                with self.assertRaises(breccia.StateError):
                    w.crush_status()


# A small box of 24 series B grains loaded 0.5, 1 and 2 MPa (docs/scenario.md, [oedometer]).
OEDOMETER = """
name = "tiny-oedometer"
test = "oedometer"
[campaign]
series = ["B"]
[oedometer]
stresses_mpa = [0.5, 1.0, 2.0]
tolerance = 0.02
balance = 0.02
min_stage_steps = 300
max_stage_steps = 20000
[material]
kn = 1.0e8
ks = 1.0e8
[generation]
count = 24
region = "box"
seed = 3
[boundary]
servo_integral = 0.0
max_wall_speed = 20.0
[compaction]
friction = 0.0
min_steps = 500
max_steps = 60000
tolerance = 0.02
balance = 0.02
[series.B]
dt_critical_fraction = 0.2
sigma_t_mpa = 1.0
sigma_c_mpa = 10.0
cohesion_mpa = 2.0
"""


class OedometerTests(unittest.TestCase):
    def test_one_oedometer_and_its_stages(self):
        with breccia.Scenario.from_string(OEDOMETER) as sc:
            self.assertEqual(sc.info["tests"], 1)
            np.testing.assert_array_equal(sc.oedometer_stresses(), [0.5e6, 1e6, 2e6])
            d = sc.oedometer_def(0)
            self.assertEqual((d["series"], d["seed_index"], d["tolerance"]), ("B", 0, 0.02))
            with sc.oedometer(0) as w:
                st = w.oedometer_status()
                self.assertEqual((st["stage"], st["stages"], st["target"]), (0, 5, 0.5e6))
                self.assertIsNone(st["last_balanced"])
                # The compaction and the two loading stages, one run_stage each.
                for k in range(3):
                    w.run_stage()
                    self.assertEqual(w.oedometer_status()["stage"], k + 1)
                s = w.oedometer_stages()
                self.assertEqual(list(s["stage"]), [0, 1, 2])
                np.testing.assert_array_equal(s["target"], [0.5e6, 1e6, 2e6])
                self.assertFalse(s["unloading"].any())
                self.assertTrue(s["balanced"].all())
                # e falls as sigma_v rises; each stage ends at its target within
                # the stated tolerance (0.02), the last one too.
                self.assertTrue(np.all(np.diff(s["sigma_v"]) > 0.0))
                self.assertTrue(np.all(np.diff(s["void_ratio"]) < 0.0))
                np.testing.assert_array_less(np.abs(s["sigma_v"] - s["target"]), 0.02 * s["target"])
                self.assertLessEqual(abs(s["sigma_v"][-1] - 2e6), 0.02 * 2e6)
                np.testing.assert_allclose(s["k0"], s["sigma_h"] / s["sigma_v"])
                np.testing.assert_allclose(s["porosity"], s["void_ratio"] / (1.0 + s["void_ratio"]))
                self.assertTrue(np.all(np.diff(s["hardin_br"]) >= 0.0))
                st = w.oedometer_status()
                self.assertEqual((st["stage"], st["unloading"], st["last_balanced"]), (3, 1, True))
                self.assertEqual(st["void_ratio"], s["void_ratio"][-1])
                # Its checkpoint resumes as an oedometer, in any handle.
                image = w.checkpoint_bytes()
                with breccia.World() as other:
                    other.load_checkpoint_bytes(image)
                    self.assertEqual(len(other.oedometer_stages()["stage"]), 3)
                    self.assertEqual(other.state_hash(), w.state_hash())

    def test_bad_oedometer_defs_are_refused(self):
        with breccia.Scenario.from_string(OEDOMETER) as sc:
            with self.assertRaises(breccia.InvalidArgument) as e:
                sc.oedometer(0, stresses=[1e6, 0.5e6])
            self.assertIn("stresses must rise", str(e.exception))
            with self.assertRaises(breccia.InvalidArgument) as e:
                sc.oedometer(0, tolerance=float("nan"))
            self.assertIn("def.tolerance", str(e.exception))
            with self.assertRaises(breccia.OutOfRange):
                sc.oedometer(1)
            with self.assertRaises(TypeError):
                sc.oedometer(0, stages=3)
        with breccia.Scenario.paper(quick=True) as sc:
            with self.assertRaises(breccia.StateError):
                sc.oedometer_def(0)  # a biaxial scenario has no oedometer units
            with small_world() as w:
                with self.assertRaises(breccia.StateError):
                    w.oedometer_status()


if __name__ == "__main__":
    unittest.main(verbosity=1)
