"""One table from libjdt's status codes to Python exceptions.

Every C error becomes an instance of :class:`JdtError` (or the subclass
for its code) carrying the code, its symbolic name and the C message,
which names the offending field and value.  Codes for bad input also
derive from :class:`ValueError`.
"""
from __future__ import annotations

from typing import Dict, Type

from ._jdt_cffi import ffi, lib


class JdtError(Exception):
    """A libjdt call failed.

    Attributes:
        code: the negative ``JDT_E_*`` status.
        name: its symbolic name, e.g. ``"JDT_E_MASS"``.
        message: the C library's message.
    """

    code: int = 0

    def __init__(self, code: int, message: str) -> None:
        self.code = code
        raw = lib.jdt_status_name(code)
        self.name = ffi.string(raw).decode() if raw != ffi.NULL else f"status {code}"
        self.message = message
        super().__init__(f"{message} ({self.name})")


class PolicyClosedError(JdtError, ValueError):
    """An operation on a :class:`jdt.Policy` after it was closed."""

    def __init__(self, message: str = "the policy is closed") -> None:
        Exception.__init__(self, message)
        self.code = 0
        self.name = "closed"
        self.message = message


# Codes that mean "your input is wrong" also derive from ValueError.
_VALUE_CODES = {
    "E_LENGTH", "E_MASS", "E_DURATION", "E_PROFILE", "E_POINT", "E_BOUNDS",
    "E_GRID_SIZE", "E_GRID_OVERFLOW", "E_CONTROL_COUNT", "E_CRITERION",
    "E_INTERP", "E_THRESHOLD", "E_ELBOW", "E_START_OUTSIDE",
    "E_START_INFEASIBLE", "E_UNREACHABLE", "E_ARGUMENT", "E_THREADS",
    "E_STAGE", "E_NULL",
}


def _class_name(suffix: str) -> str:
    return "".join(part.capitalize() for part in suffix[2:].split("_")) + "Error"


#: code -> exception class, built from the C status table
ERRORS: Dict[int, Type[JdtError]] = {}


def _build() -> None:
    for attr in sorted(dir(lib)):
        if not attr.startswith("JDT_E_"):
            continue
        suffix = attr[4:]
        code = getattr(lib, attr)
        bases = (JdtError, ValueError) if suffix in _VALUE_CODES else (JdtError,)
        cls = type(_class_name(suffix), bases, {"code": code, "__doc__": ffi.string(
            lib.jdt_strerror(code)).decode().capitalize() + f" ({attr})."})
        cls.__module__ = __name__
        globals()[cls.__name__] = cls
        ERRORS[code] = cls


_build()


def raise_for(rc: int, err) -> None:
    """Raise the exception of status rc with the message in err (a jdt_error*)."""
    if rc == 0:
        return
    msg = ffi.string(err.message).decode("utf-8", "replace") if err is not None else ""
    raise ERRORS.get(rc, JdtError)(rc, msg or ffi.string(lib.jdt_strerror(rc)).decode())


__all__ = ["JdtError", "PolicyClosedError", "ERRORS", "raise_for"] + [
    c.__name__ for c in ERRORS.values()]
