"""Names of a package imported on first use (PEP 562), so that importing the package stays cheap.

A package lists ``_EXPORTS`` (name -> its submodule) and defines::

    _LAZY = LazyExports(__name__, _EXPORTS, globals())

    def __getattr__(name: str) -> Any:
        return _LAZY.get(name)

It imports only :mod:`importlib`: every package may use it.
"""

from __future__ import annotations

import importlib
from collections.abc import Mapping, MutableMapping
from typing import Any

__all__ = ["LazyExports"]


class LazyExports:
    """The lazily imported names of package ``package``: ``exports`` maps each name to its
    submodule; a name once imported is kept in ``namespace`` (the package's globals), so later
    lookups do not come here again (``cache=False``: looked up every time)."""

    def __init__(
        self,
        package: str,
        exports: Mapping[str, str],
        namespace: MutableMapping[str, Any],
        *,
        cache: bool = True,
    ) -> None:
        self.package = package
        self.exports = exports
        self.namespace = namespace
        self.cache = cache

    def get(self, name: str) -> Any:
        """The attribute ``name`` of the package, imported from its submodule."""
        module = self.exports.get(name)
        if module is None:
            raise AttributeError(f"module {self.package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(f".{module}", self.package), name)
        if self.cache:
            self.namespace[name] = value
        return value
