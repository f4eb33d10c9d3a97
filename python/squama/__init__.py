"""squama from Python: the model of a snake's ventral scale catching on a
flexible pillar (Marvi, Cook, Streator, Hu), over libsquama (cffi).

    import squama
    r = squama.run("examples/engagement_active.ini", set={"scale.theta_free_deg": 12})
    r.summary["max_horizontal_disp_mm"]      # the values of summary.csv, typed
    r.timeseries["base_angle_deg"]           # the columns of timeseries.csv, numpy arrays
    r.frame()                                # the same as a pandas DataFrame
    s = squama.sweep("examples/fig7_sweep_quick.ini")   # s.csv is sweep.csv; s.columns, s.grid()
    z = squama.sensitivity("examples/sensitivity_active.ini")  # z.indices, z.sobol_csv

Runs happen in this process, by the library the squama command uses: the
same inputs give the command's numbers.  World, Model, State and Integrator
build and step any world without a run file.  docs/python.md has the rest.
"""
from ._lib import ffi, lib, library as _library
from ._run import (Error, InputError, NumericalError, Result, Run, SweepResult, key_range,
                   keys, run, status_name, sweep)
from ._sensitivity import SensitivityResult, sensitivity
from ._world import MATERIALS, Integrator, Model, State, StepError, World

__all__ = ["run", "sweep", "sensitivity", "keys", "key_range", "Run", "Result", "SweepResult",
           "SensitivityResult", "World", "Model", "State",
           "Integrator", "Error", "InputError", "NumericalError", "StepError", "version",
           "git_revision", "library_path", "MATERIALS"]


def version():
    """The library's version ("0.2.0")."""
    return ffi.string(lib.sq_version()).decode()


def git_revision():
    """The git revision the library was built from."""
    return ffi.string(lib.sq_git_revision()).decode()


def library_path():
    """The libsquama file this package loaded."""
    return _library


__version__ = version()
