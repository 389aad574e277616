"""pysph_wrap: the Python layer of sph2d, a two-fluid WCSPH solver for gravity currents.

Python writes the case (namelist), the Fortran core computes, Python reads,
analyses and plots the output (Clawpack's split).  The physics lives only in
the Fortran library; this package never re-implements it.
"""
from .errors import SPHError
from .case import Case
from .runner import run, check, find_executable
from .io import load, Run
from .analysis import summary, front_speed

__all__ = ["SPHError", "Case", "run", "check", "find_executable", "load", "Run", "summary", "front_speed"]
__version__ = "0.1.0"
