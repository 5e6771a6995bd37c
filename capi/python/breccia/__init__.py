"""breccia: 2D discrete-element simulation of breakable convex polygons.

A ctypes binding of the C API (include/breccia/breccia.h). The library is
found through the BRECCIA_LIBRARY environment variable, else a build/lib of
the source tree, else the system's. State arrays are returned as numpy
arrays; a failing call raises a BrcError subclass carrying the library's
message. See docs/bindings-python.md.
"""
from . import _proto as constants
from ._lib import build_info as _build_info
from ._lib import lib as _cdll
from ._lib import path as library_path
from .errors import (BrcError, BufferTooSmall, FileError, InternalError, InvalidArgument, InvalidHandle,
                     OutOfMemory, OutOfRange, ReplayMismatch, StateError)
from .world import STAGES, Scenario, World, replay, sample_csv_header

ABI_VERSION = constants.ABI_VERSION
# The package's version: the project's (CMakeLists.txt), checked by the ctest cli_install.
__version__ = "0.2.0"


def version():
    """The loaded library's version string."""
    return _cdll.brc_version_string().decode()


def abi_version():
    return int(_cdll.brc_abi_version())


def build_info():
    """What the library was built with, as a dict."""
    from .world import _struct_dict
    return _struct_dict(_build_info())


def status_name(status):
    return _cdll.brc_status_name(int(status)).decode()


__all__ = ["__version__", "World", "Scenario", "replay", "sample_csv_header", "version", "abi_version", "build_info",
           "status_name", "library_path", "constants", "STAGES", "BrcError", "InvalidArgument", "OutOfRange",
           "BufferTooSmall", "InvalidHandle", "FileError", "StateError", "ReplayMismatch", "OutOfMemory",
           "InternalError", "ABI_VERSION"]
