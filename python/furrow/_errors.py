"""The exceptions of the furrow package."""


class InputError(ValueError):
    """A scenario or study file (or an override) that Furrow refuses.

    Carries where the problem is, as Furrow's command line prints it:
    ``file``, ``line`` and ``column`` (0 when unknown), ``field`` (the
    dotted field path, '' for file-level problems) and ``problem`` (what is
    wrong, with the value and what was expected). ``str(e)`` is the whole
    message, e.g. ``scenario.yaml:12:5 controller.cruise_speed_mps: ...``.
    """

    file = ""
    line = 0
    column = 0
    field = ""
    problem = ""


class LcmLogError(ValueError):
    """An LCM log that cannot be read: names the file and the byte offset."""
