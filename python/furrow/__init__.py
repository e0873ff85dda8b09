"""Furrow from Python: load and run scenarios, run studies, and use the
plant models and controllers one step at a time.

    import furrow
    sc = furrow.load_scenario("config/scenarios/asubot_route.yaml",
                              overrides={"controller.cruise_speed_mps": 1.2})
    result = furrow.run(sc)
    result.summary["xte_max_m"], result.trace["xte"]      # dict, NumPy array

Every function raises furrow.InputError (a ValueError carrying ``file``,
``line``, ``column``, ``field`` and ``problem``) for input Furrow refuses,
with the message ``furrow validate`` would print.
"""
import json
import math
import os

from ._errors import InputError, LcmLogError
from . import _core
from .lcm_log import iter_events, read_lcm_log

__all__ = [
    "InputError", "LcmLogError", "Scenario", "RunResult", "load_scenario", "run", "run_study",
    "plant", "controller", "PathTracker", "read_lcm_log", "iter_events",
]

Scenario = _core.Scenario


def _yaml_text(value):
    """An override value as the YAML text Furrow's loader reads."""
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return ".nan"
        if math.isinf(value):
            return ".inf" if value > 0 else "-.inf"
        return repr(value)  # the shortest text that reads back exactly
    if isinstance(value, str):
        return value
    if isinstance(value, (list, tuple, dict)):
        return json.dumps(value)  # JSON is YAML flow style
    raise TypeError(f"override value {value!r}: expected a number, bool, str, list, dict or None")


def load_scenario(path, overrides=None):
    """Loads and checks a scenario file, with fields replaced.

    ``overrides`` maps dotted field paths to values, applied in order, as
    ``furrow run --set PATH=VALUE`` and a study apply them
    (``{"controller.cruise_speed_mps": 1.2, "sensors.tag_readers.0.half_length_m": 0.1}``).
    A value is a number, bool, list or dict, or a str taken as YAML text;
    None removes the key. Raises InputError with the file, line and field.
    """
    items = [(str(k), _yaml_text(v)) for k, v in (overrides or {}).items()]
    return _core.load_scenario(os.fspath(path), items)


class RunResult:
    """One run: ``summary`` (the dict summary.json would hold), ``trace``
    ({column: NumPy array}, trace.csv's columns; feeding_phase is a list of
    str) and ``columns`` ({file: {column: {"unit", "meaning"}}})."""

    def __init__(self, summary, trace, columns):
        self.summary = summary
        self.trace = trace
        self.columns = columns

    @property
    def ok(self):
        return self.summary.get("status") == "ok"

    def trace_frame(self):
        """The trace as a pandas DataFrame (pandas must be installed)."""
        import pandas as pd

        return pd.DataFrame(self.trace)

    def __repr__(self):
        return (f"RunResult({self.summary.get('scenario')!r}, status={self.summary.get('status')!r}, "
                f"{len(next(iter(self.trace.values()), []))} trace rows)")


def run(scenario):
    """Runs a loaded scenario (load_scenario) in process and returns a
    RunResult; writes no file. A run that fails (a solver failure) returns
    with summary["status"] == "failed" and its message."""
    if not isinstance(scenario, Scenario):
        raise TypeError("run() takes a Scenario from furrow.load_scenario(path)")
    r = _core.run(scenario)
    return RunResult(r["summary"], r["trace"], r["columns"])


def run_study(path, out, jobs=0, resume=False):
    """Runs a study file into the directory ``out``, as ``furrow study PATH
    --out OUT --jobs JOBS [--resume]``: the same runs.csv, candidates.csv,
    summary.json and the rest, bit for bit. ``jobs`` 0 is every core.
    Returns the study's summary.json as a dict, with "files": the paths
    written. Raises InputError for a bad study and for an ``out`` that
    holds an earlier study without ``resume``."""
    if isinstance(jobs, bool) or not isinstance(jobs, int):
        raise TypeError(f"jobs = {jobs!r}: expected an int (0 for all cores)")
    r = _core.run_study(os.fspath(path), os.fspath(out), jobs, bool(resume))
    with open(os.path.join(os.fspath(out), "summary.json"), encoding="utf-8") as f:
        summary = json.load(f)
    summary["files"] = r["files"]
    return summary


def plant(scenario):
    """The scenario vehicle's plant model, for its right-hand side:
    ``num_states``, ``initial_state()``, ``set_inputs({"speed_cmd_mps": ...,
    "steer_cmd_rad": ...})`` (held until set again), ``derivatives(t_s, x)``
    (x' as a NumPy array) and ``outputs(t_s, x)`` (pose, speeds, mass)."""
    return _core.Plant(scenario)


def controller(scenario):
    """The scenario's mission controller, stepped by hand:
    ``step(t_s, pose=(x_m, y_m, yaw_rad))`` returns the controlled values
    (dict); ``done`` is true when the route is complete. Only the pose
    sensor is fed: controllers that need other sensors (the EKF controller)
    see none of them."""
    return _core.Controller(scenario)


def PathTracker(method, waypoints, **params):
    """A path tracker (lateral_error, line_segment, pure_pursuit, stanley,
    heading_error) on the polyline through ``waypoints`` [(x, y), ...].
    ``params`` are TrackerParams fields (lookahead_m, wheelbase_m,
    steer_max_rad, ...). ``steer(x_m, y_m, yaw_rad, speed_mps)`` returns the
    steer command (rad); ``lateral_error_m`` the last cross-track error."""
    p = _core.TrackerParams()
    for k, v in params.items():
        if not hasattr(p, k):
            names = ", ".join(n for n in dir(p) if not n.startswith("_"))
            raise TypeError(f"PathTracker: unknown parameter '{k}' (parameters: {names})")
        setattr(p, k, float(v))
    return _core.PathTracker(method, [(float(x), float(y)) for x, y in waypoints], p)
