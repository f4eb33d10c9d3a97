"""Finding and loading libsquama (cffi, ABI mode: no compiler needed).

The library is looked for, in order:
  1. $SQUAMA_LIBRARY, a path to libsquama.so.N (nothing else is tried then);
  2. installed: where `cmake --install` put it, relative to this package
     (the package's _install.py says where, from the install layout);
  3. the source tree: ../../build/libsquama.so (python/squama -> build/),
     as tools/setup.sh builds it.
The C declarations come from squama_cdef.h, generated from squama.h when the
library is built (tools/gen-cdef.sh): beside this package when installed,
in the build folder's python/ beside the library otherwise.  So the
declarations always match the library that is loaded.
"""
import os

import cffi

_here = os.path.dirname(os.path.abspath(__file__))


def _candidates():
    env = os.environ.get("SQUAMA_LIBRARY")
    if env:
        yield env, [os.path.join(os.path.dirname(env), "python", "squama_cdef.h"),
                    os.path.join(_here, "squama_cdef.h")]
        return
    try:
        from . import _install  # written by cmake --install
    except ImportError:
        _install = None
    if _install is not None:
        yield (os.path.normpath(os.path.join(_here, _install.LIBDIR, _install.SONAME)),
               [os.path.join(_here, "squama_cdef.h")])
    build = os.path.normpath(os.path.join(_here, "..", "..", "build"))
    yield (os.path.join(build, "libsquama.so"), [os.path.join(build, "python", "squama_cdef.h")])


def _load():
    tried = []
    for path, cdefs in _candidates():
        cdef = next((c for c in cdefs if os.path.isfile(c)), None)
        if not os.path.isfile(path):
            tried.append(path + " (missing)")
            continue
        if cdef is None:
            tried.append("%s (its declarations squama_cdef.h are missing: looked for %s)"
                         % (path, " and ".join(cdefs)))
            continue
        ffi = cffi.FFI()
        with open(cdef, encoding="utf-8") as f:
            ffi.cdef(f.read())
        return ffi, ffi.dlopen(path), path
    raise ImportError(
        "squama: no usable libsquama (tried: %s).  Build it with tools/setup.sh "
        "(source tree), install it with cmake --install, or set SQUAMA_LIBRARY to "
        "libsquama.so.N" % ", ".join(tried))


ffi, lib, library = _load()
