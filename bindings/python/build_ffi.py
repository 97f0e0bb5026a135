"""Emit the C source of the jdt._jdt_cffi extension (cffi API mode).

Run by Meson: build_ffi.py CDEF OUTPUT.c.  The compiler that builds the
output checks every declaration of the cdef against include/jdt.h.
"""
import sys

import cffi


def main(cdef_path: str, out_path: str) -> None:
    ffi = cffi.FFI()
    with open(cdef_path, encoding="utf-8") as f:
        ffi.cdef(f.read())
    ffi.set_source("jdt._jdt_cffi", '#include "jdt.h"\n')
    ffi.emit_c_code(out_path)


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2])
