"""STRAGEN from Python: learn a topological map of a robot's states, plan on it.

The work is done by the Rust crates (stragen-map, stragen-plan, kanguera-data,
urdf-model); arrays go in and out as numpy float64. Long calls release the GIL; Ctrl-C
interrupts a training.

    >>> import stragen
    >>> data, layout = stragen.generate("sequential", n=1000)
    >>> m = stragen.train(data, layout, p=0.01)
    >>> report = m.prune(data, preserve_connectivity=True)
    >>> t = m.plan(data[0], data[-1], planner="optimal", criterion="angles")
    >>> t.rows.shape[1] == len(layout)
    True
"""

from stragen._stragen import (
    CollisionError,
    DataError,
    Layout,
    Map,
    MapFileError,
    NoRouteError,
    ParameterError,
    StragenError,
    Trajectory,
    generate,
    generate_urdf,
    load,
    read_bag,
    read_csv,
    train,
)

__all__ = [
    "CollisionError",
    "DataError",
    "Layout",
    "Map",
    "MapFileError",
    "NoRouteError",
    "ParameterError",
    "StragenError",
    "Trajectory",
    "generate",
    "generate_urdf",
    "load",
    "read_bag",
    "read_csv",
    "train",
]
__version__ = "0.1.0"
