"""sinsrot: error analysis of rotation-modulated strapdown inertial navigation systems.

The Python face of the sinsrot engine (Rust): the same scenarios, runs and sweeps as the
``sinsrot`` command, with results as pandas DataFrames, dicts and NumPy arrays.

- :class:`Scenario`: a validated scenario (``from_file``, ``from_toml``, ``shipped``,
  ``with_overrides``, ``to_toml``). Scenario values are in the file's units (°, °/h, µg,
  ppm, arcsec, s, m), with the unit in each key's name.
- :func:`run`: one run; ``Result.summary`` is the CLI's ``summary.json``,
  ``Result.series`` the logged error, truth, navigation and turntable histories;
  ``analytic=True`` adds the analytic prediction (``Result.prediction``, ``pred_`` columns).
- :func:`predict`: the analytic prediction alone: predicted mean error and 1σ of every
  quantity over time, as the CLI's ``/analytic`` MCAP channel, and its ``pred_`` statistics.
- :func:`sweep`: the rows of the CLI's ``summary.csv`` for a parameter sweep, on local
  threads or on a ``dask.distributed`` cluster, as a ``pandas.DataFrame``.
- :func:`tolerance`: calibration tolerances, as ``sinsrot tolerance``: the largest residual of
  each turntable angle that keeps an error inside a budget, each confirmed by simulation, as
  a ``pandas.DataFrame``.
- :func:`budget`: the error budget, as ``sinsrot budget``: what each error source alone
  contributes to each error, predicted in one pass of the linear model, optionally verified
  by simulation, as a ``pandas.DataFrame``.
- :func:`align`: the self-alignment alone, as ``sinsrot align``: its 1 Hz history as a
  ``pandas.DataFrame``, the final values in its ``attrs``.
- :func:`read_mcap`: the MCAP logs the CLI writes, as NumPy arrays per topic and field.
- :mod:`sinsrot.equivalent`: the paper's equivalent-error equations (2)-(12), vectorized
  over NumPy arrays, in SI units (rad, rad/s, m/s², s).

A scenario key or argument value that the engine does not allow raises
:class:`ScenarioError`, a ``ValueError`` with the message the CLI prints (without its
``sinsrot: `` prefix), which names the key, the value and what is allowed; the three are its
attributes ``key``, ``value`` and ``allowed``. The engine's other refusals (run limits) are
``ValueError``; an argument of the wrong kind is a ``TypeError`` naming it. A file past the
limit of its kind (a scenario file past 4 MiB, an MCAP log from a pipe past 32 MiB), a device
or a directory raises :class:`InputLimitError`, and work above 1,000 runs or 1,000 simulated
run-hours without ``yes=True`` :class:`WorkLimitError`, both ``ValueError`` subclasses naming
the limit (docs/limits.md).
"""

from . import equivalent
from ._align import align
from ._budget import budget
from ._core import InputLimitError, Scenario, ScenarioError, WorkLimitError, __version__
from ._mcap import read_mcap, read_mcap_metadata
from ._run import Result, predict, prediction_columns, run, series_columns
from ._sweep import sweep
from ._tolerance import tolerance

__all__ = [
    "InputLimitError",
    "Result",
    "Scenario",
    "ScenarioError",
    "WorkLimitError",
    "__version__",
    "align",
    "budget",
    "equivalent",
    "predict",
    "prediction_columns",
    "read_mcap",
    "read_mcap_metadata",
    "run",
    "series_columns",
    "sweep",
    "tolerance",
]
