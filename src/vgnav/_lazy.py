"""Names of a package loaded on first use (PEP 562), so that importing the package loads none of its modules."""

import importlib

__all__ = ["lazy_names"]


def lazy_names(package: str, names: dict[str, str], module_globals: dict):
    """The ``__getattr__`` and ``__dir__`` of ``package``, whose attribute ``name`` is ``name`` in the module
    ``package.names[name]``, imported when first asked for and then kept in ``module_globals``."""

    def __getattr__(name):
        if name in names:
            value = getattr(importlib.import_module(f"{package}.{names[name]}"), name)
            module_globals[name] = value
            return value
        raise AttributeError(f"module {package!r} has no attribute {name!r}")

    def __dir__():
        return sorted(set(module_globals) | set(names))

    return __getattr__, __dir__
