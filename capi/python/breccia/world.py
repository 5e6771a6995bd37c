"""Pythonic wrappers: World (a brc_world), Scenario (a brc_scenario), replay().
State arrays come back as numpy arrays that the caller owns (copies made by
the library into numpy's memory: they never go stale)."""
import ctypes

import numpy as np

from . import _proto as P
from ._lib import call, lib
from .errors import ReplayMismatch

_F64 = np.float64
_I32 = np.int32


def _ptr(a, ctype):
    return None if a is None else a.ctypes.data_as(ctypes.POINTER(ctype))


def _struct_dict(s):
    out = {}
    for name, _ in s._fields_:
        if name in ("cookie", "reserved"):
            continue
        v = getattr(s, name)
        if isinstance(v, bytes):
            v = v.decode("utf-8", "replace")
        elif isinstance(v, ctypes.Structure):
            v = _struct_dict(v)
        out[name.rstrip("_")] = v
    return out


def _xy(points):
    """(n, 2) float64 C-contiguous copy of a sequence of points."""
    a = np.ascontiguousarray(points, dtype=_F64)
    if a.ndim != 2 or a.shape[1] != 2:
        raise ValueError(f"points must have shape (n, 2), got {a.shape}")
    return a


def _opt_array(v, n, name):
    if v is None:
        return None
    a = np.ascontiguousarray(v, dtype=_F64).reshape(-1)
    if a.shape[0] != n:
        raise ValueError(f"{name} has {a.shape[0]} values, expected {n}")
    return a


_SPLITS = {"none": P.SPLIT_NONE, "voronoi": P.SPLIT_VORONOI, "chords": P.SPLIT_CHORDS}
_MODES = {"velocity": P.WALL_VELOCITY, "stress": P.WALL_STRESS}
_SIMD = {"auto": P.SIMD_AUTO, "scalar": P.SIMD_SCALAR, "avx2": P.SIMD_AVX2, "avx512": P.SIMD_AVX512}
_LAWS = {"area_depth": P.LAW_AREA_DEPTH, "energy_conserving": P.LAW_ENERGY_CONSERVING}
STAGES = {P.STAGE_COMPACTION: "compaction", P.STAGE_SHEAR: "shear", P.STAGE_DONE: "done"}
CRUSH_ENDS = {P.CRUSH_END_NONE: "none", P.CRUSH_END_FORCE_DROP: "force_drop",
              P.CRUSH_END_MAX_DISPLACEMENT: "max_displacement", P.CRUSH_END_SPLIT: "split"}


def _apply_config(c, fields):
    for k, v in fields.items():
        if k == "gravity":
            c.gravity_x, c.gravity_y = float(v[0]), float(v[1])
        elif k == "simd":
            c.simd = _SIMD[v] if isinstance(v, str) else int(v)
        elif k == "contact_law":
            c.contact_law = _LAWS[v] if isinstance(v, str) else int(v)
        elif k in ("threads",):
            c.threads = int(v)
        elif k in ("dt", "damp_t", "damp_r", "gravity_x", "gravity_y", "skin", "dt_safety"):
            setattr(c, k, float(v))
        else:
            raise TypeError(f"unknown config field {k!r}")


class World:
    """A simulation world. World(dt=..., gravity=(gx, gy), damp_t=..., seed=...)
    makes an empty one; Scenario.test(k) makes a protocol world. Use as a
    context manager or call close(); ids are 0-based ints, units SI."""

    def __init__(self, *, seed=0, refuse_unsafe_dt=True, _handle=None, **config):
        self._h = ctypes.c_void_p()
        if _handle is not None:
            self._h = _handle
            return
        d = P.WorldDef()
        call("brc_world_def_default", ctypes.byref(d))
        _apply_config(d.config, config)
        d.seed = int(seed)
        d.refuse_unsafe_dt = 1 if refuse_unsafe_dt else 0
        # The ABI this package was written for: a library of another one refuses.
        call("brc_world_create_abi", P.ABI_VERSION, ctypes.byref(d), ctypes.byref(self._h))

    # ---- lifetime -----------------------------------------------------------
    def close(self):
        if self._h:
            h, self._h = self._h, ctypes.c_void_p()
            call("brc_world_destroy", h)

    @property
    def valid(self):
        """True while the handle is live (brc_world_is_valid)."""
        return bool(lib.brc_world_is_valid(self._h))

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __del__(self):
        try:
            self.close()
        except Exception:
            pass

    @property
    def handle(self):
        return self._h

    # ---- building -------------------------------------------------------------
    def add_material(self, *, density=None, kn=None, ks=None, mu=None):
        d = P.MaterialDef()
        call("brc_material_def_default", ctypes.byref(d))
        for k, v in (("density", density), ("kn", kn), ("ks", ks), ("mu", mu)):
            if v is not None:
                setattr(d, k, float(v))
        out = P.i32()
        call("brc_world_add_material", self._h, ctypes.byref(d), ctypes.byref(out))
        return out.value

    def add_bond_strength(self, *, sigma_t=None, sigma_c=None, cohesion=None, mu_b=None):
        d = P.BondStrengthDef()
        call("brc_bond_strength_def_default", ctypes.byref(d))
        for k, v in (("sigma_t", sigma_t), ("sigma_c", sigma_c), ("cohesion", cohesion), ("mu_b", mu_b)):
            if v is not None:
                setattr(d, k, float(v))
        out = P.i32()
        call("brc_world_add_bond_strength", self._h, ctypes.byref(d), ctypes.byref(out))
        return out.value

    def add_polygon(self, points, material=0):
        """points: (n, 2) world-frame vertices, m, counter-clockwise. Returns the body id."""
        xy = _xy(points)
        out = P.i32()
        call("brc_world_add_polygon", self._h, _ptr(xy, P.f64), xy.shape[0], int(material), ctypes.byref(out))
        return out.value

    @staticmethod
    def _base_def(material, bond_strength, split, pieces, seed, lambda_, min_edge_fraction):
        d = P.BaseParticleDef()
        call("brc_base_particle_def_default", ctypes.byref(d))
        d.material, d.bond_strength = int(material), int(bond_strength)
        d.split = _SPLITS[split] if isinstance(split, str) else int(split)
        d.pieces, d.seed = int(pieces), int(seed)
        if lambda_ is not None:
            d.lambda_ = float(lambda_)
        if min_edge_fraction is not None:
            d.min_edge_fraction = float(min_edge_fraction)
        return d

    def add_base_particle(self, points, *, material=0, bond_strength=0, split="voronoi", pieces=4, seed=0,
                          lambda_=None, min_edge_fraction=None):
        """A breakable particle: the polygon split into bonded pieces. Returns range(first, first + count)."""
        xy = _xy(points)
        d = self._base_def(material, bond_strength, split, pieces, seed, lambda_, min_edge_fraction)
        first, count = P.i32(), P.i32()
        call("brc_world_add_base_particle", self._h, _ptr(xy, P.f64), xy.shape[0], ctypes.byref(d),
             ctypes.byref(first), ctypes.byref(count))
        return range(first.value, first.value + count.value)

    def add_base_particle_parts(self, parts, *, material=0, bond_strength=0, lambda_=None,
                                min_edge_fraction=None):
        """A breakable particle from explicit pieces (a list of (n, 2) arrays)."""
        arrays = [_xy(p) for p in parts]
        offsets = np.zeros(len(arrays) + 1, dtype=_I32)
        offsets[1:] = np.cumsum([a.shape[0] for a in arrays])
        xy = np.ascontiguousarray(np.concatenate(arrays) if arrays else np.zeros((0, 2)), dtype=_F64)
        d = self._base_def(material, bond_strength, P.SPLIT_NONE, 1, 0, lambda_, min_edge_fraction)
        first, count = P.i32(), P.i32()
        call("brc_world_add_base_particle_parts", self._h, _ptr(xy, P.f64), _ptr(offsets, P.i32), len(arrays),
             ctypes.byref(d), ctypes.byref(first), ctypes.byref(count))
        return range(first.value, first.value + count.value)

    def add_bond(self, i, j, p0, p1, kn, ks, strength=0):
        out = P.i32()
        call("brc_world_add_bond", self._h, int(i), int(j), float(p0[0]), float(p0[1]), float(p1[0]), float(p1[1]),
             float(kn), float(ks), int(strength), ctypes.byref(out))
        return out.value

    def add_box_walls(self, x0, y0, x1, y1, material=0):
        """Walls bottom, right, top, left of [x0, x1] x [y0, y1]; returns the first id."""
        out = P.i32()
        call("brc_world_add_box_walls", self._h, float(x0), float(y0), float(x1), float(y1), int(material),
             ctypes.byref(out))
        return out.value

    def set_wall(self, wall, mode="velocity", velocity=0.0, target_stress=0.0):
        m = _MODES[mode] if isinstance(mode, str) else int(mode)
        call("brc_world_set_wall", self._h, int(wall), m, float(velocity), float(target_stress))

    def set_wall_servo(self, wall, servo_alpha, max_speed, mu=0.0):
        call("brc_world_set_wall_servo", self._h, int(wall), float(servo_alpha), float(max_speed), float(mu))

    @property
    def config(self):
        c = P.Config()
        call("brc_world_get_config", self._h, ctypes.byref(c))
        return _struct_dict(c)

    def set_config(self, **fields):
        c = P.Config()
        call("brc_world_get_config", self._h, ctypes.byref(c))
        _apply_config(c, fields)
        call("brc_world_set_config", self._h, ctypes.byref(c))

    # ---- stepping ----------------------------------------------------------------
    def check_time_step(self):
        t = P.TimeStepCheck()
        call("brc_world_check_time_step", self._h, ctypes.byref(t))
        return _struct_dict(t)

    def step(self, n=1):
        call("brc_world_step", self._h, int(n))

    # ---- reading ------------------------------------------------------------------
    @property
    def counts(self):
        c = P.Counts()
        call("brc_world_get_counts", self._h, ctypes.byref(c))
        return _struct_dict(c)

    @property
    def step_stats(self):
        s = P.StepStats()
        call("brc_world_get_step_stats", self._h, ctypes.byref(s))
        return _struct_dict(s)

    def _arrays(self, name, lead, spec):
        """Size query, then one fill of every array of `spec` [(key, dtype)]."""
        n = P.i32()
        call(name, self._h, *lead, 0, *([None] * len(spec)), ctypes.byref(n))
        out = {k: np.empty(n.value, dtype=t) for k, t in spec}
        ptrs = [_ptr(out[k], P.f64 if t == _F64 else P.i32) for k, t in spec]
        call(name, self._h, *lead, n.value, *ptrs, ctypes.byref(n))
        return out

    def bodies(self):
        """x, y (m), angle (rad), vx, vy (m/s), omega (rad/s), fx, fy (N), torque (N m) per body."""
        return self._arrays("brc_world_get_bodies", (), [(k, _F64) for k in (
            "x", "y", "angle", "vx", "vy", "omega", "fx", "fy", "torque")])

    def body_properties(self):
        return self._arrays("brc_world_get_body_properties", (), [
            ("mass", _F64), ("inertia", _F64), ("area", _F64), ("radius", _F64), ("material", _I32),
            ("base", _I32)])

    def vertices(self):
        """(xy, offsets): world-frame vertices (nv, 2) and per-body offsets (bodies + 1)."""
        n = P.i32()
        call("brc_world_get_vertex_offsets", self._h, 0, None, ctypes.byref(n))
        offsets = np.empty(n.value, dtype=_I32)
        call("brc_world_get_vertex_offsets", self._h, n.value, _ptr(offsets, P.i32), ctypes.byref(n))
        call("brc_world_get_vertices", self._h, 0, None, ctypes.byref(n))
        xy = np.empty((n.value, 2), dtype=_F64)
        call("brc_world_get_vertices", self._h, n.value, _ptr(xy, P.f64), ctypes.byref(n))
        return xy, offsets

    def polygons(self):
        """The world-frame polygon of each body, a list of (n, 2) arrays."""
        xy, off = self.vertices()
        return [xy[off[b]:off[b + 1]] for b in range(len(off) - 1)]

    _CONTACT = [("fn", _F64), ("ft", _F64), ("nx", _F64), ("ny", _F64), ("px", _F64), ("py", _F64),
                ("depth", _F64), ("area", _F64)]

    def contacts(self):
        return self._arrays("brc_world_get_contacts", (), [("i", _I32), ("j", _I32)] + self._CONTACT)

    def wall_contacts(self):
        return self._arrays("brc_world_get_wall_contacts", (), [("wall", _I32), ("body", _I32)] + self._CONTACT)

    def bonds(self):
        return self._arrays("brc_world_get_bonds", (), [
            ("i", _I32), ("j", _I32), ("base", _I32), ("mode", _I32), ("fn", _F64), ("fs", _F64),
            ("moment", _F64), ("length", _F64)])

    def _records(self, name, lead, cls):
        n = P.i32()
        call(name, self._h, *lead, 0, None, ctypes.byref(n))
        arr = (cls * max(n.value, 1))()
        call(name, self._h, *lead, n.value, arr, ctypes.byref(n))
        return np.ctypeslib.as_array(arr)[: n.value].copy()

    def break_events(self, first=0):
        """Bond failures from event `first` on, as a numpy structured array."""
        return self._records("brc_world_get_break_events", (int(first),), P.BreakEvent)

    def walls(self):
        """Every wall's state, as a numpy structured array."""
        return self._records("brc_world_get_walls", (), P.WallState)

    def fragments(self):
        """(labels per body, fragment count)."""
        n, nf = P.i32(), P.i32()
        call("brc_world_get_fragments", self._h, 0, None, ctypes.byref(n), None)
        labels = np.empty(n.value, dtype=_I32)
        call("brc_world_get_fragments", self._h, n.value, _ptr(labels, P.i32), ctypes.byref(n), ctypes.byref(nf))
        return labels, nf.value

    def state_hash(self):
        h = P.u64()
        call("brc_world_state_hash", self._h, ctypes.byref(h))
        return h.value

    def state_hash_hex(self):
        b = ctypes.create_string_buffer(17)
        call("brc_world_state_hash_hex", self._h, b, 17)
        return b.value.decode()

    # ---- writing -------------------------------------------------------------------
    def _set(self, name, first, values, names):
        n = next((len(np.ravel(v)) for v in values if v is not None), 0)
        arrays = [_opt_array(v, n, k) for v, k in zip(values, names)]
        call(name, self._h, int(first), n, *[_ptr(a, P.f64) for a in arrays])

    def set_positions(self, x=None, y=None, angle=None, first=0):
        self._set("brc_world_set_positions", first, (x, y, angle), ("x", "y", "angle"))

    def set_velocities(self, vx=None, vy=None, omega=None, first=0):
        self._set("brc_world_set_velocities", first, (vx, vy, omega), ("vx", "vy", "omega"))

    # ---- files ---------------------------------------------------------------------
    def save_checkpoint(self, path):
        call("brc_world_save_checkpoint", self._h, str(path).encode())

    def load_checkpoint(self, path):
        call("brc_world_load_checkpoint", self._h, str(path).encode())

    def checkpoint_bytes(self):
        size = P.i64()
        call("brc_world_save_checkpoint_buffer", self._h, None, 0, ctypes.byref(size))
        b = (ctypes.c_uint8 * size.value)()
        call("brc_world_save_checkpoint_buffer", self._h, b, size.value, ctypes.byref(size))
        return bytes(b)

    def load_checkpoint_bytes(self, data):
        b = (ctypes.c_uint8 * len(data)).from_buffer_copy(data)
        call("brc_world_load_checkpoint_buffer", self._h, b, len(data))

    def record_start(self, path, hash_every=None, checkpoint_every=None):
        d = P.RecordDef()
        call("brc_record_def_default", ctypes.byref(d))
        if hash_every is not None:
            d.hash_every = int(hash_every)
        if checkpoint_every is not None:
            d.checkpoint_every = int(checkpoint_every)
        call("brc_record_start", self._h, str(path).encode(), ctypes.byref(d))

    def record_stop(self):
        call("brc_record_stop", self._h)

    @property
    def recording(self):
        a = P.i32()
        call("brc_record_active", self._h, ctypes.byref(a))
        return bool(a.value)

    # ---- protocol worlds -----------------------------------------------------------
    def protocol_status(self):
        s = P.ProtocolStatus()
        call("brc_world_get_protocol_status", self._h, ctypes.byref(s))
        d = _struct_dict(s)
        d["stage_name"] = STAGES.get(d["stage"], "?")
        d["series"] = chr(d["series"])
        return d

    def run_stage(self, max_steps=2**62):
        n = P.i64()
        call("brc_world_run_stage", self._h, int(max_steps), ctypes.byref(n))
        return n.value

    def sample(self):
        """The curves.csv row as a dict: the same names (units in the suffix), in
        the same order, the values as the C struct holds them (not rounded)."""
        s = P.Sample()
        call("brc_world_get_sample", self._h, ctypes.byref(s))
        d = _struct_dict(s)
        return {name: d[SAMPLE_FIELDS[name]] for name in sample_csv_header().split(",")}

    def sample_csv(self):
        n = P.i32()
        call("brc_world_get_sample_csv", self._h, None, 0, ctypes.byref(n))
        b = ctypes.create_string_buffer(n.value + 1)
        call("brc_world_get_sample_csv", self._h, b, n.value + 1, ctypes.byref(n))
        return b.value.decode()

    # ---- crush worlds ---------------------------------------------------------------
    def crush_status(self):
        """A crush world's state as a dict (brc_crush_status: forces N/m, stresses
        Pa, lengths m), with `end` the end reason's name and `series` a letter."""
        s = P.CrushStatus()
        call("brc_world_get_crush_status", self._h, ctypes.byref(s))
        d = _struct_dict(s)
        d["end"] = CRUSH_ENDS.get(d["end_reason"], "?")
        d["series"] = chr(d["series"])
        return d

    def crush_curve(self):
        """(displacement in m, force in N/m): the force-displacement curve's
        points as curve.csv has them, since the world was made or loaded."""
        a = self._arrays("brc_world_get_crush_curve", (), [("displacement", _F64), ("force", _F64)])
        return a["displacement"], a["force"]

    def fragment_sizes(self):
        """(area in m^2, equivalent diameter in m) of each fragment, in label order."""
        a = self._arrays("brc_world_get_fragment_sizes", (), [("area", _F64), ("diameter", _F64)])
        return a["area"], a["diameter"]

    # ---- oedometer worlds -------------------------------------------------------------
    def oedometer_status(self):
        """An oedometer world's state as a dict (brc_oedometer_status: stresses Pa,
        compression +; lengths m): its stage, target, sigma_v, sigma_h, K0, void
        ratio, bonds broken...; `series` a letter, `last_balanced` None before a
        stage has ended."""
        s = P.OedometerStatus()
        call("brc_world_get_oedometer_status", self._h, ctypes.byref(s))
        d = _struct_dict(s)
        d["series"] = chr(d["series"])
        d["last_balanced"] = None if d["last_balanced"] < 0 else bool(d["last_balanced"])
        return d

    def oedometer_stages(self):
        """The finished stages as stages.csv has them: a dict of arrays, one element
        per stage (stage, unloading, balanced, target, sigma_v, sigma_h, k0,
        void_ratio, porosity, bonds_broken, hardin_br, einav_br, ...; Pa, m)."""
        n = P.i32()
        call("brc_world_get_oedometer_stages", self._h, 0, None, ctypes.byref(n))
        rows = (P.OedometerStage * max(n.value, 1))()
        call("brc_world_get_oedometer_stages", self._h, n.value, rows, ctypes.byref(n))
        out = {}
        for name, ctype in P.OedometerStage._fields_:
            if name == "reserved":
                continue
            dtype = _F64 if ctype is P.f64 else np.int64 if ctype is P.i64 else _I32
            out[name] = np.array([getattr(rows[k], name) for k in range(n.value)], dtype=dtype)
        for k in ("unloading", "balanced"):
            out[k] = out[k].astype(bool)
        return out


# curves.csv's column -> the field of struct brc_sample (docs/outputs.md). The
# struct also has s1_boundary and s3_boundary, the larger and smaller of the
# two boundary stresses, which curves.csv leaves out.
SAMPLE_FIELDS = {
    "step": "step", "time_s": "time", "stage": "stage", "axial_strain": "axial_strain",
    "volumetric_strain": "volumetric_strain", "width_m": "width", "height_m": "height", "area_m2": "area",
    "sxx_boundary_pa": "sxx_boundary", "syy_boundary_pa": "syy_boundary", "sin_phi_boundary": "sin_phi_boundary",
    "sxx_pa": "sxx", "syy_pa": "syy", "sxy_pa": "sxy", "s1_pa": "s1", "s3_pa": "s3", "sin_phi": "sin_phi",
    "stress_angle_rad": "stress_angle", "z": "z", "z_no_rattlers": "z_no_rattlers", "contacts": "contacts",
    "rattlers": "rattlers", "fragments": "fragments", "fabric_a": "fabric_a", "fabric_theta_rad": "fabric_theta",
    "a_n": "a_n", "a_t": "a_t", "eq7": "eq7", "bonds_broken_pct": "bonds_broken_pct",
    "particles_broken_pct": "particles_broken_pct", "breaks_tension": "breaks_tension",
    "breaks_compression": "breaks_compression", "breaks_shear": "breaks_shear",
    "kinetic_energy_j": "kinetic_energy", "max_overlap_rel": "max_overlap_rel",
    "mean_overlap_rel": "mean_overlap_rel", "unbalanced": "unbalanced",
}


def sample_csv_header():
    n = P.i32()
    call("brc_sample_csv_header", None, 0, ctypes.byref(n))
    b = ctypes.create_string_buffer(n.value + 1)
    call("brc_sample_csv_header", b, n.value + 1, ctypes.byref(n))
    return b.value.decode()


class Scenario:
    """A campaign of biaxial tests: Scenario.load(path), Scenario.from_string(toml),
    Scenario.paper(quick=False). test(k) makes the protocol world of test k."""

    def __init__(self, handle):
        self._h = handle

    @classmethod
    def load(cls, path):
        h = ctypes.c_void_p()
        call("brc_scenario_load_file", str(path).encode(), ctypes.byref(h))
        return cls(h)

    @classmethod
    def from_string(cls, toml):
        h = ctypes.c_void_p()
        call("brc_scenario_load_string", toml.encode(), ctypes.byref(h))
        return cls(h)

    @classmethod
    def paper(cls, quick=False):
        h = ctypes.c_void_p()
        call("brc_scenario_paper", 1 if quick else 0, ctypes.byref(h))
        return cls(h)

    def close(self):
        if self._h:
            h, self._h = self._h, ctypes.c_void_p()
            call("brc_scenario_destroy", h)

    @property
    def valid(self):
        """True while the handle is live (brc_scenario_is_valid)."""
        return bool(lib.brc_scenario_is_valid(self._h))

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def __del__(self):
        try:
            self.close()
        except Exception:
            pass

    @property
    def info(self):
        i = P.ScenarioInfo()
        call("brc_scenario_get_info", self._h, ctypes.byref(i))
        return _struct_dict(i)

    def tests(self):
        """[(series, sigma3 in Pa)] in the CLI's order."""
        out = []
        for k in range(self.info["tests"]):
            s, p = P.i32(), P.f64()
            call("brc_scenario_get_test", self._h, k, ctypes.byref(s), ctypes.byref(p))
            out.append((chr(s.value), p.value))
        return out

    def test(self, index=0, threads=1):
        h = ctypes.c_void_p()
        call("brc_world_create_test_abi", P.ABI_VERSION, self._h, int(index), int(threads), ctypes.byref(h))
        return World(_handle=h)

    def crush_def(self, index=None):
        """The crush def of grain `index` of a crush scenario (sizes, then grains,
        as `breccia plan` lists them) as a dict; None: the defaults."""
        d = P.CrushDef()
        if index is None:
            call("brc_crush_def_default", ctypes.byref(d))
        else:
            call("brc_scenario_get_crush_def", self._h, int(index), ctypes.byref(d))
        out = _struct_dict(d)
        out["series"] = chr(out["series"]) if out["series"] else None
        return out

    def crush(self, index=None, threads=1, **fields):
        """A crush world: grain `index` of a crush scenario (or the defaults'
        grain when None) made of the scenario's series, with any def field
        replaced (diameter=..., force_drop=..., series="B", ...)."""
        d = P.CrushDef()
        if index is None:
            call("brc_crush_def_default", ctypes.byref(d))
        else:
            call("brc_scenario_get_crush_def", self._h, int(index), ctypes.byref(d))
        names = {n for n, _ in P.CrushDef._fields_} - {"cookie", "reserved"}
        for k, v in fields.items():
            if k not in names:
                raise TypeError(f"unknown crush def field {k!r}")
            if k == "series":
                v = ord(v) if isinstance(v, str) else int(v or 0)
            setattr(d, k, v)
        h = ctypes.c_void_p()
        call("brc_world_create_crush_abi", P.ABI_VERSION, self._h, ctypes.byref(d), int(threads), ctypes.byref(h))
        return World(_handle=h)

    def oedometer_stresses(self):
        """The loading stresses of an oedometer scenario, Pa (rising; the first is the compaction's)."""
        n = P.i32()
        call("brc_scenario_get_oedometer_stresses", self._h, 0, None, ctypes.byref(n))
        out = np.empty(n.value, dtype=_F64)
        call("brc_scenario_get_oedometer_stresses", self._h, n.value, _ptr(out, P.f64), ctypes.byref(n))
        return out

    def oedometer_def(self, index=None):
        """The oedometer def of unit `index` of an oedometer scenario (series, then
        samples, as `breccia plan` lists them) as a dict; None: the defaults."""
        d = P.OedometerDef()
        if index is None:
            call("brc_oedometer_def_default", ctypes.byref(d))
        else:
            call("brc_scenario_get_oedometer_def", self._h, int(index), ctypes.byref(d))
        out = _struct_dict(d)
        out["series"] = chr(out["series"])
        return out

    def oedometer(self, index=None, stresses=None, threads=1, **fields):
        """An oedometer world: unit `index` of an oedometer scenario (or the
        defaults' sample when None) made of the scenario's series, loaded through
        `stresses` (Pa, rising; None: the scenario's list), with any def field
        replaced (tolerance=..., max_stage_steps=..., series="A", ...)."""
        d = P.OedometerDef()
        if index is None:
            call("brc_oedometer_def_default", ctypes.byref(d))
        else:
            call("brc_scenario_get_oedometer_def", self._h, int(index), ctypes.byref(d))
        names = {n for n, _ in P.OedometerDef._fields_} - {"cookie"}
        for k, v in fields.items():
            if k not in names:
                raise TypeError(f"unknown oedometer def field {k!r}")
            if k == "series":
                v = ord(v) if isinstance(v, str) else int(v)
            setattr(d, k, v)
        s = None if stresses is None else np.ascontiguousarray(stresses, dtype=_F64)
        ptr, count = (None, 0) if s is None else (_ptr(s, P.f64), len(s))
        h = ctypes.c_void_p()
        call("brc_world_create_oedometer_abi", P.ABI_VERSION, self._h, ctypes.byref(d), ptr, count, int(threads),
             ctypes.byref(h))
        return World(_handle=h)


def replay(path, from_checkpoint=0):
    """Replays a run record; returns brc_replay's result as a dict, or raises
    ReplayMismatch (with .result) if the replay diverged."""
    r = P.ReplayResult()
    s = lib.brc_replay(str(path).encode(), int(from_checkpoint), ctypes.byref(r))
    result = _struct_dict(r)
    if s == P.REPLAY_MISMATCH:
        e = ReplayMismatch(lib.brc_last_error_message().decode("utf-8", "replace"), s)
        e.result = result
        raise e
    if s != P.OK:
        from .errors import raise_for
        raise_for(s, lib.brc_last_error_message().decode("utf-8", "replace"))
    return result
