import math

import pytest

from pegbt.core.units import DIMENSIONS, DISPLAY, UnitError, format_quantity, parse_quantity


@pytest.mark.parametrize(
    ("text", "dimension", "si"),
    [
        ("0.3 mm", "length", 0.3e-3),
        ("25 deg", "angle", math.radians(25)),
        ("10 N", "force", 10.0),
        ("2 N m", "torque", 2.0),
        ("2 Nm", "torque", 2.0),
        ("250 ms", "time", 0.25),
        ("5 mm/s", "velocity", 5e-3),
        ("10 deg/s", "angular_velocity", math.radians(10)),
        ("500 N/m", "stiffness", 500.0),
        ("1e3 N s/m", "damping", 1e3),
        ("10 N m/rad", "rotational_stiffness", 10.0),
        ("9.81 m/s^2", "acceleration", 9.81),
        ("125 Hz", "frequency", 125.0),
        ("0.01 kg m^2", "inertia", 0.01),
        ("50 %", "dimensionless", 0.5),
        (0.004, "time", 0.004),
        (3, "force", 3.0),
    ],
)
def test_quantities_convert_to_si(text: object, dimension: str, si: float) -> None:
    assert parse_quantity(text, dimension) == pytest.approx(si)


@pytest.mark.parametrize(
    ("text", "dimension", "gist"),
    [
        ("10 N", "length", "'10 N' is a force, expected a length"),
        ("25 deg", "length", "expected a length"),
        ("0.3 mmm", "length", "unknown unit 'mmm' in '0.3 mmm' (did you mean 'mm'?)"),
        ("3 sec", "time", "(did you mean 's'?)"),
        ("fast", "velocity", "'fast' is not a number with a unit"),
        (True, "time", "expected a time"),
        ([1, 2], "time", "expected a time"),
        ("3 mm", "angle", "'3 mm' is a length, expected an angle like '25 deg'"),
        ("3 mm", "angular_velocity", "expected an angular velocity"),
    ],
)
def test_bad_quantities_say_why(text: object, dimension: str, gist: str) -> None:
    with pytest.raises(UnitError) as caught:
        parse_quantity(text, dimension)
    assert gist in str(caught.value)


def test_an_angle_is_not_dimensionless() -> None:
    with pytest.raises(UnitError):
        parse_quantity("25 deg", "dimensionless")


@pytest.mark.parametrize(
    ("si", "dimension", "shown"),
    [
        (0.0003, "length", "0.3 mm"),
        (0.0253, "length", "25.3 mm"),
        (1.0, "length", "1 m"),
        (0.999, "length", "999 mm"),
        (-0.0253, "length", "-25.3 mm"),
        (0.0, "length", "0 mm"),  # alone, a zero is shown in the unit people mean
        (0.0, "time", "0 s"),
        (math.radians(25), "angle", "25 deg"),
        (0.25, "time", "250 ms"),
        (60.0, "time", "60 s"),
        (1e-9, "time", "1 ns"),
        (2e-4, "time", "200 us"),
        (0.09, "mass", "90 g"),
        (0.005, "velocity", "5 mm/s"),
        (2.0, "torque", "2 N m"),
        (0.5, "dimensionless", "0.5"),
        (0.5, None, "0.5"),
    ],
)
def test_quantities_are_shown_in_the_units_people_write(si: float, dimension: str | None, shown: str) -> None:
    assert format_quantity(si, dimension) == shown


def test_every_dimension_has_a_display_unit_that_parses_back() -> None:
    assert set(DISPLAY) == set(DIMENSIONS)
    for dimension in DIMENSIONS:
        for value in (1.234e-4, 0.02, 3.5, 1234.5):
            assert parse_quantity(format_quantity(value, dimension), dimension) == pytest.approx(value, rel=1e-5)


@pytest.mark.parametrize(
    ("written", "dimension", "hint"),
    [
        ("3 sec", "length", "(a length is written in mm, m)"),  # not 's': a length takes no time unit
        ("3 sec", "time", "(did you mean 's'?)"),
        ("3 mmm", "length", "(did you mean 'mm'?)"),
        ("3 degrees", "angle", "(did you mean 'deg'?)"),
    ],
)
def test_a_unit_hint_suggests_only_units_of_the_field_s_dimension(written: str, dimension: str, hint: str) -> None:
    from pegbt.core.units import UnitError, parse_quantity

    with pytest.raises(UnitError) as info:
        parse_quantity(written, dimension)
    assert str(info.value).endswith(hint)


def test_declared_values_read_as_their_declaration_wrote_them() -> None:
    """A default or bound declared in SI (`0.01` rad) was shown converted (`0.572958 deg`):
    it is shown as declared where the display unit needs more digits than the declaration."""
    import math

    from pegbt.core.units import format_declared

    assert format_declared(0.01, "angle") == "0.01 rad"
    assert format_declared(1.0, "angular_velocity") == "1 rad/s"
    assert format_declared(math.radians(3), "angle") == "3 deg"  # declared in degrees: shown in degrees
    assert format_declared(0.0003, "length") == "0.3 mm"
    assert format_declared(0.0, "angle", beside=0.5) == "0 rad"  # a zero bound takes its neighbour's unit
    assert format_declared(2.0**31, None) == "2147483648"  # a whole number in full, not 2.14748e+09


def test_every_registered_default_and_range_is_short_and_parses_back() -> None:
    import re

    from pegbt.core.fields import REQUIRED
    from pegbt.skills.registry import SkillRegistry

    for name, cls in SkillRegistry.default().items():
        for param, field in cls.params.items():
            shown = field.display(field.default)
            for text in (shown, field.describe_ranges()):
                for number in re.findall(r"-?\d[\d.]*(?:e[-+]?\d+)?", text):
                    digits = len(number.split("e")[0].lstrip("-").replace(".", "").lstrip("0"))
                    assert digits <= 4 or float(number).is_integer(), f"{name}.{param}: {text}"
            if field.default is not REQUIRED and field.type is float and field.dimension is not None:
                assert field.coerce(shown) == pytest.approx(field.default, rel=1e-5), f"{name}.{param}: {shown}"
