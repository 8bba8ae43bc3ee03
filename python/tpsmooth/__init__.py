"""Smoothing CNC tool paths inside a tolerance band, with a proof that they stay inside.

read() a G-code, DXF, JSON or CSV file into passes, smooth() a pass's path
within a tolerance R (mm), analyze(), plan() and curvature() of a path, write() paths to any
format, smooth_file() a G-code program file to file as `tpsmooth smooth` does.
Errors raise tpsmooth.Error (ParseError, IoError, InvalidArgument,
Unsupported) with the place they are about: "FILE:LINE:COL: message".
"""
from ._tpsmooth import (  # noqa: F401
    Error,
    InvalidArgument,
    IoError,
    ParseError,
    Pass,
    Program,
    SmoothResult,
    Spline,
    Unsupported,
    analyze,
    curvature,
    plan,
    read,
    smooth,
    smooth_file,
    write,
)
