"""Quantities written as strings with units ("0.3 mm", "25 deg", "2 N m", "250 ms"), to SI.

A dimension is an exponent vector over (m, kg, s, rad). The angle is kept as its own base so
that "25 deg" cannot be passed where a length is wanted. A bare number is SI.
"""

from __future__ import annotations

import math
import re

from pegbt.core.diagnostics import did_you_mean

Exponents = tuple[int, int, int, int]  # m, kg, s, rad


class UnitError(ValueError):
    """A value with a missing, unknown or wrongly dimensioned unit."""


_UNITS: dict[str, tuple[float, Exponents]] = {
    "m": (1.0, (1, 0, 0, 0)),
    "cm": (1e-2, (1, 0, 0, 0)),
    "mm": (1e-3, (1, 0, 0, 0)),
    "um": (1e-6, (1, 0, 0, 0)),
    "µm": (1e-6, (1, 0, 0, 0)),
    "kg": (1.0, (0, 1, 0, 0)),
    "g": (1e-3, (0, 1, 0, 0)),
    "s": (1.0, (0, 0, 1, 0)),
    "ms": (1e-3, (0, 0, 1, 0)),
    "us": (1e-6, (0, 0, 1, 0)),
    "min": (60.0, (0, 0, 1, 0)),
    "rad": (1.0, (0, 0, 0, 1)),
    "mrad": (1e-3, (0, 0, 0, 1)),
    "deg": (math.pi / 180.0, (0, 0, 0, 1)),
    "N": (1.0, (1, 1, -2, 0)),
    "mN": (1e-3, (1, 1, -2, 0)),
    "kN": (1e3, (1, 1, -2, 0)),
    "Nm": (1.0, (2, 1, -2, 0)),
    "Hz": (1.0, (0, 0, -1, 0)),
    "kHz": (1e3, (0, 0, -1, 0)),
    "%": (1e-2, (0, 0, 0, 0)),
}

_SPELLED_OUT = {
    "sec": "s",
    "secs": "s",
    "second": "s",
    "seconds": "s",
    "msec": "ms",
    "degree": "deg",
    "degrees": "deg",
    "radian": "rad",
    "radians": "rad",
    "meter": "m",
    "metre": "m",
    "newton": "N",
    "hertz": "Hz",
}

DIMENSIONS: dict[str, tuple[Exponents, str]] = {
    "dimensionless": ((0, 0, 0, 0), "0.5"),
    "length": ((1, 0, 0, 0), "0.3 mm"),
    "mass": ((0, 1, 0, 0), "0.2 kg"),
    "time": ((0, 0, 1, 0), "250 ms"),
    "angle": ((0, 0, 0, 1), "25 deg"),
    "force": ((1, 1, -2, 0), "10 N"),
    "torque": ((2, 1, -2, 0), "2 N m"),
    "velocity": ((1, 0, -1, 0), "5 mm/s"),
    "acceleration": ((1, 0, -2, 0), "9.81 m/s^2"),
    "angular_velocity": ((0, 0, -1, 1), "10 deg/s"),
    "frequency": ((0, 0, -1, 0), "125 Hz"),
    "stiffness": ((0, 1, -2, 0), "500 N/m"),
    "damping": ((0, 1, -1, 0), "50 N s/m"),
    "rotational_stiffness": ((2, 1, -2, -1), "10 N m/rad"),
    "rotational_damping": ((2, 1, -1, -1), "1 N m s/rad"),
    "inertia": ((2, 1, 0, 0), "0.01 kg m^2"),
}

_NUMBER = re.compile(r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)\s*(.*?)\s*$")
_FACTOR = re.compile(r"^([^\s^]+?)(?:\^([-+]?\d+))?$")


def _describe(exponents: Exponents) -> str:
    for name, (dims, _) in DIMENSIONS.items():
        if dims == exponents:
            return f"a {name.replace('_', ' ')}" if name != "dimensionless" else "dimensionless"
    return "of another dimension"


def _parse_unit(unit: str, value: str) -> tuple[float, Exponents]:
    numerator, _, denominator = unit.partition("/")
    scale, dims = 1.0, [0, 0, 0, 0]
    for sign, part in ((1, numerator), (-1, denominator)):
        for token in part.replace("*", " ").replace("·", " ").split():
            match = _FACTOR.match(token)
            name, power = (match.group(1), int(match.group(2) or 1)) if match else (token, 1)
            if name not in _UNITS:
                hint = did_you_mean(name, _UNITS)
                if not hint and name.lower() in _SPELLED_OUT:
                    hint = f" (did you mean '{_SPELLED_OUT[name.lower()]}'?)"
                raise UnitError(f"unknown unit '{name}' in '{value}'{hint}")
            factor, exps = _UNITS[name]
            scale *= factor ** (sign * power)
            dims = [d + sign * power * e for d, e in zip(dims, exps, strict=True)]
    return scale, (dims[0], dims[1], dims[2], dims[3])


def parse_quantity(value: object, dimension: str) -> float:
    """SI value of `value` (a number, SI, or a string "number unit") of the given dimension."""
    expected, example = DIMENSIONS[dimension]
    if isinstance(value, bool):
        raise UnitError(f"expected {_describe(expected)} like '{example}', got {value!r}")
    if isinstance(value, int | float):
        return float(value)
    if not isinstance(value, str):
        raise UnitError(f"expected {_describe(expected)} like '{example}', got {value!r}")
    match = _NUMBER.match(value)
    if not match:
        raise UnitError(f"'{value}' is not a number with a unit (like '{example}')")
    number, unit = float(match.group(1)), match.group(2)
    if not unit:
        return number
    scale, dims = _parse_unit(unit, value)
    if dims != expected:
        raise UnitError(f"'{value}' is {_describe(dims)}, expected {_describe(expected)} like '{example}'")
    return number * scale
