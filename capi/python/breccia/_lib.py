"""Loads libbreccia and checks that it is the library this package was
written for: the same ABI version and the same struct layouts."""
import ctypes
import ctypes.util
import os

from . import _proto as P
from .errors import BrcError, raise_for


def _candidates():
    env = os.environ.get("BRECCIA_LIBRARY")
    if env:
        yield env
        return
    here = os.path.dirname(os.path.abspath(__file__))
    root = os.path.normpath(os.path.join(here, "..", "..", ".."))  # capi/python/breccia -> repo root
    for build in ("build", "build-capi", "build-debug", "build-asan", "build-clang"):
        yield os.path.join(root, build, "lib", "libbreccia.so")
    # installed: <prefix>/lib/python3/dist-packages/breccia -> <prefix>/lib
    prefix = os.path.normpath(os.path.join(here, "..", "..", "..", ".."))
    yield os.path.join(prefix, "lib", "libbreccia.so")
    found = ctypes.util.find_library("breccia")
    if found:
        yield found
    yield "libbreccia.so.0"


def _load():
    errors = []
    for path in _candidates():
        if os.path.sep in path and not os.path.exists(path):
            continue
        try:
            return ctypes.CDLL(path), path
        except OSError as e:
            errors.append(f"{path}: {e}")
    raise ImportError("cannot load libbreccia (set BRECCIA_LIBRARY to its path): " + "; ".join(errors))


lib, path = _load()

for _name, (_res, _args) in P.PROTOTYPES.items():
    try:
        _f = getattr(lib, _name)
    except AttributeError as e:
        raise ImportError(f"{path} lacks {_name}: an older library than this package") from e
    _f.restype = _res
    _f.argtypes = _args

if lib.brc_abi_version() != P.ABI_VERSION:
    raise ImportError(f"{path} has ABI version {lib.brc_abi_version()}, this package needs {P.ABI_VERSION}")


def call(name, *args):
    """Calls a brc_ function; raises the BrcError subclass of its status."""
    s = getattr(lib, name)(*args)
    if s != P.OK:
        raise_for(s, lib.brc_last_error_message().decode("utf-8", "replace"))


def build_info():
    info = P.BuildInfo()
    call("brc_build_info", ctypes.byref(info))
    return info


def _check_layouts():
    info = build_info()
    want = {
        "build_info": P.BuildInfo, "config": P.Config, "world_def": P.WorldDef, "material_def": P.MaterialDef,
        "bond_strength_def": P.BondStrengthDef, "base_particle_def": P.BaseParticleDef, "counts": P.Counts,
        "step_stats": P.StepStats, "time_step_check": P.TimeStepCheck, "break_event": P.BreakEvent,
        "wall_state": P.WallState, "record_def": P.RecordDef, "replay_result": P.ReplayResult,
        "scenario_info": P.ScenarioInfo, "protocol_status": P.ProtocolStatus, "sample": P.Sample,
    }
    for k, cls in want.items():
        theirs = getattr(info, "sizeof_" + k)
        if theirs != ctypes.sizeof(cls):
            raise ImportError(f"{path}: sizeof({k}) is {theirs}, this package has {ctypes.sizeof(cls)}")
    # Structs added after brc_build_info_t was fixed: brc_struct_size.
    for name in ("brc_crush_def", "brc_crush_status", "brc_oedometer_def", "brc_oedometer_status",
                 "brc_oedometer_stage"):
        n = P.i32()
        call("brc_struct_size", name.encode(), ctypes.byref(n))
        if n.value != ctypes.sizeof(P.STRUCTS[name]):
            raise ImportError(f"{path}: sizeof({name}) is {n.value}, this package has "
                              f"{ctypes.sizeof(P.STRUCTS[name])}")
    if info.sizeof_status != ctypes.sizeof(P.status) or info.sizeof_pointer != ctypes.sizeof(ctypes.c_void_p):
        raise ImportError(f"{path}: status or pointer size differs from this package's")


_check_layouts()
__all__ = ["lib", "path", "call", "build_info", "BrcError"]
