"""Launch-vehicle MDO framework: vehicle definitions, coupled model, studies, sweeps and
recording. The public names are those of mdo.api, also reachable as `mdo.<name>`:

    import mdo
    study = mdo.load_study("studies/small_launcher.toml")

They are imported on first use, so `import mdo` (and the import of any one submodule,
such as mdo.sweep in a sweep worker) stays cheap and loads no more than it needs.
"""

import importlib
import importlib.util

import components  # noqa: F401  (keeps OpenMDAO's report folders out of the working directory)


def __getattr__(name):
    """A public name of mdo.api, imported with it on first use (a submodule is not one:
    the import system then loads it)."""
    if not name.startswith("__") and importlib.util.find_spec(f"{__name__}.{name}") is None:
        api = importlib.import_module("mdo.api")
        if name in api.__all__:
            return getattr(api, name)
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
