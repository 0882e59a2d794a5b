"""Quantities written as strings with units ("0.3 mm", "25 deg", "2 N m", "250 ms"), to SI,
and back again for people (`format_quantity`: listings and messages read as tree files are
written, `0.3 mm`, not `0.0003`).

A dimension is an exponent vector over (m, kg, s, rad). The angle is kept as its own base so
that "25 deg" cannot be passed where a length is wanted. A bare number is SI.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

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
    "ns": (1e-9, (0, 0, 1, 0)),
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


@dataclass(frozen=True)
class Display:
    """How a dimension is shown. `units`, small to large: a value is shown in the largest of them
    it is at least 1 of (0.0003 m -> 0.3 mm, 1 m -> 1 m, 0.25 s -> 250 ms). `si` names the unit
    a bare number is read in. `meant`, where set, is the unit a person usually means by a bare
    number there (0.3 for a clearance is 0.3 m, 25 for a tilt 25 rad), with its name in words:
    messages about a bare number of that dimension say how it was read."""

    units: tuple[str, ...]
    si: str
    meant: tuple[str, str] | None = None


DISPLAY: dict[str, Display] = {
    "dimensionless": Display(("",), ""),
    "length": Display(("mm", "m"), "m", ("mm", "millimetres")),
    "mass": Display(("g", "kg"), "kg"),
    "time": Display(("ns", "us", "ms", "s"), "s"),  # down to ns: a bound like "above 1 ns" reads as one
    "angle": Display(("deg",), "rad", ("deg", "degrees")),
    "force": Display(("N",), "N"),
    "torque": Display(("N m",), "N m"),
    "velocity": Display(("mm/s", "m/s"), "m/s", ("mm/s", "millimetres per second")),
    "acceleration": Display(("m/s^2",), "m/s^2"),
    "angular_velocity": Display(("deg/s",), "rad/s", ("deg/s", "degrees per second")),
    "frequency": Display(("Hz", "kHz"), "Hz"),
    "stiffness": Display(("N/m",), "N/m"),
    "damping": Display(("N s/m",), "N s/m"),
    "rotational_stiffness": Display(("N m/rad",), "N m/rad"),
    "rotational_damping": Display(("N m s/rad",), "N m s/rad"),
    "inertia": Display(("kg m^2",), "kg m^2"),
}


def describe_dimension(dimension: str) -> str:
    """The dimension in words with its article: `a length`, `an angle`, `dimensionless`."""
    if dimension == "dimensionless":
        return "dimensionless"
    words = dimension.replace("_", " ")
    return f"{'an' if words[0] in 'aeiou' else 'a'} {words}"


def _describe(exponents: Exponents) -> str:
    for name, (dims, _) in DIMENSIONS.items():
        if dims == exponents:
            return describe_dimension(name)
    return "of another dimension"


def _unknown_unit_hint(name: str, expected: Exponents | None) -> str:
    """A suggestion for an unknown unit; where the dimension is known, only units of it (a
    length written '3 sec' is not told to write 's')."""
    candidates = [u for u, (_, dims) in _UNITS.items() if expected is None or dims == expected]
    hint = did_you_mean(name, candidates)
    spelled = _SPELLED_OUT.get(name.lower())
    if not hint and spelled is not None and spelled in candidates:
        hint = f" (did you mean '{spelled}'?)"
    if not hint and expected is not None:
        kind = next((d for d, (dims, _) in DIMENSIONS.items() if dims == expected), None)
        if kind is not None and kind in DISPLAY and DISPLAY[kind].units != ("",):
            hint = f" ({describe_dimension(kind)} is written in {', '.join(DISPLAY[kind].units)})"
    return hint


def _parse_unit(unit: str, value: str, expected: Exponents | None = None) -> tuple[float, Exponents]:
    numerator, _, denominator = unit.partition("/")
    scale, dims = 1.0, [0, 0, 0, 0]
    single = len(unit.replace("*", " ").replace("·", " ").replace("/", " ").split()) == 1
    for sign, part in ((1, numerator), (-1, denominator)):
        for token in part.replace("*", " ").replace("·", " ").split():
            match = _FACTOR.match(token)
            name, power = (match.group(1), int(match.group(2) or 1)) if match else (token, 1)
            if name not in _UNITS:
                # a unit of one word must be of the field's dimension; of a compound, its parts need not
                hint = _unknown_unit_hint(name, expected if single else None)
                raise UnitError(f"unknown unit '{name}' in '{value}'{hint}")
            factor, exps = _UNITS[name]
            scale *= factor ** (sign * power)
            dims = [d + sign * power * e for d, e in zip(dims, exps, strict=True)]
    return scale, (dims[0], dims[1], dims[2], dims[3])


def parse_unit(unit: str, written: str = "") -> tuple[float, Exponents]:
    """The SI scale and the dimension of `unit` ("mm", "N m", "mm/s", "m/s^2"), for quantities
    whose dimension is not declared (a script's `travel += 0.5 mm`); `written`, the text it was
    read from, for messages. Raises UnitError for an unknown unit."""
    return _parse_unit(unit, written or unit)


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
    scale, dims = _parse_unit(unit, value, expected)
    if dims != expected:
        raise UnitError(f"'{value}' is {_describe(dims)}, expected {_describe(expected)} like '{example}'")
    return number * scale


def _number(value: float) -> str:
    """`value` in at most 6 significant digits; a whole number as it is (a seed bound 2147483648)."""
    if float(value).is_integer() and abs(value) < 1e15:
        return str(int(value))
    return f"{value:g}"


def format_quantity(value: float, dimension: str | None, beside: float = 0.0) -> str:
    """`value` (SI) as a person writes it, in the display unit of its dimension (`DISPLAY`):
    `0.3 mm`, `25 deg`, `250 ms`. It parses back with `parse_quantity` to `value` up to the 6
    significant digits shown. Without a dimension, the bare number. A zero has no size to
    choose a unit by: it takes the unit `beside` (the other bound of a range, another component)
    is shown in, `[0 mm, 3 mm]`, else the unit a person means (`0 mm`, `0 deg`) or SI (`0 s`)."""
    if dimension is None or dimension == "dimensionless" or not math.isfinite(value):
        return _number(value)
    display = DISPLAY[dimension]
    size = abs(value) or (abs(beside) if math.isfinite(beside) else 0.0)
    if size == 0.0:
        return f"0 {display.meant[0] if display.meant else display.si}"
    units = display.units
    scales = [_parse_unit(unit, unit)[0] for unit in units]
    chosen = next((i for i in reversed(range(len(units))) if size >= scales[i] * (1 - 1e-12)), 0)
    return f"{_number(value / scales[chosen])} {units[chosen]}"


def _digits(number: str) -> int:
    """The significant digits of a number as `_number` writes it: 3 in `0.572` and `5.72e-05`."""
    mantissa = number.split("e")[0].lstrip("-").replace(".", "").lstrip("0")
    return len(mantissa)


# A declared value (a default, a range bound) shown in its display unit with more digits than this
# was written in another unit: in SI, as the declaration wrote it (0.01 rad, not 0.572958 deg)
DECLARED_DIGITS = 4


def format_declared(value: float, dimension: str | None, beside: float = 0.0) -> str:
    """A declared value as its declaration reads: in the display unit of its dimension when that
    is how it was written (`3 deg` from `math.radians(3)`, `0.3 mm` from `0.0003`), else in SI,
    where the declaration wrote it (`0.01 rad`, `1 rad/s`, not `0.572958 deg`, `57.2958 deg/s`).
    Both parse back to `value` (to the 6 digits shown)."""
    if value == 0.0 and beside != 0.0 and math.isfinite(beside) and dimension not in (None, "dimensionless"):
        return f"0 {format_declared(beside, dimension).split(' ', 1)[1]}"  # a zero in the unit of its neighbour
    shown = format_quantity(value, dimension, beside)
    if dimension is None or dimension == "dimensionless" or not math.isfinite(value) or value == 0.0:
        return shown
    si = f"{_number(value)} {DISPLAY[dimension].si}"
    if _digits(shown.split(" ")[0]) > DECLARED_DIGITS and _digits(_number(value)) < _digits(shown.split(" ")[0]):
        return si
    return shown


def bare_number_hint(value: object, dimension: str | None) -> str:
    """For a bare number where its dimension's SI unit is seldom what is meant, how it was read:
    `0.3 is read as 0.3 m; write "0.3 mm" if you meant millimetres`; else an empty string."""
    if isinstance(value, str):  # "0.3", a number in quotes, is as bare as 0.3
        match = _NUMBER.match(value)
        if not match or match.group(2):
            return ""
        value = float(match.group(1))
    if dimension is None or isinstance(value, bool) or not isinstance(value, int | float):
        return ""
    display = DISPLAY[dimension]
    if display.meant is None:
        return ""
    unit, words = display.meant
    number = _number(value)
    return f'{number} is read as {number} {display.si}; write "{number} {unit}" if you meant {words}'
