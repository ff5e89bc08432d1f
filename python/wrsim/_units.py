"""Values with units, as the CLI's options take them: a number (SI) or a string such as
'25kN', '100km/h', '10um', '2.5m', parsed by the library's unit parser (wr_quantity_parse,
wrsim/units.h), the one the CLI uses."""


def quantity(name, value, kind):
    """value (a number in SI units, a string with a unit, or None) as a float in SI units.
    kind: 'number', 'force', 'mass', 'length', 'time', 'freq', 'speed', 'stiffness',
    'stiffness_per_m', 'hertz', 'damping', 'damping_per_m', 'mass_per_m'. A bad value raises
    WrsimValueError naming name, the value and the unit expected."""
    if value is None:
        return None
    if isinstance(value, str):
        from . import _parse_quantity
        return _parse_quantity(name, value, kind)
    return float(value)
