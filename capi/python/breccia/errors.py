"""Exceptions for the statuses of the C API; each carries the library's message."""
from . import _proto as P


class BrcError(Exception):
    """A C API call failed. `status` is the brc_status code, `message` the
    library's message (also str(e))."""

    status = None

    def __init__(self, message, status=None):
        super().__init__(message)
        self.message = message
        if status is not None:
            self.status = status


class InvalidArgument(BrcError, ValueError):
    status = P.INVALID_ARGUMENT


class OutOfRange(BrcError, IndexError):
    status = P.OUT_OF_RANGE


class BufferTooSmall(BrcError):
    status = P.BUFFER_TOO_SMALL


class InvalidHandle(BrcError):
    status = P.INVALID_HANDLE


class FileError(BrcError, OSError):
    status = P.FILE_ERROR


class StateError(BrcError, RuntimeError):
    status = P.STATE_ERROR


class ReplayMismatch(BrcError):
    """A replay diverged; `result` holds what brc_replay found."""

    status = P.REPLAY_MISMATCH
    result = None


class OutOfMemory(BrcError, MemoryError):
    status = P.OUT_OF_MEMORY


class InternalError(BrcError):
    status = P.INTERNAL_ERROR


_BY_STATUS = {c.status: c for c in (InvalidArgument, OutOfRange, BufferTooSmall, InvalidHandle, FileError,
                                    StateError, ReplayMismatch, OutOfMemory, InternalError)}


def raise_for(status, message):
    cls = _BY_STATUS.get(status, BrcError)
    raise cls(message, status)
