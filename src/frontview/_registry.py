"""A small name -> class registry shared by every family of strategies.

Controllers, target-motion models, robot bodies, team policies, assignment
rules, target estimators and robot localizers are each looked up by the name
that scenario files and the CLI use; this one class gives them one behaviour:
a class decorator to register, and a lookup whose error
(:class:`~frontview.errors.UnknownNameError`) names the family, suggests the
closest name and lists the valid ones.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterator, Mapping
from typing import Any, TypeVar

from .errors import ParameterError, UnknownNameError

__all__ = ["Registry"]

T = TypeVar("T")
C = TypeVar("C", bound=type)


class Registry(Mapping[str, type[T]]):
    """Classes of one family keyed by their ``name`` class attribute.

    A read-only mapping of name to class; :meth:`lookup` and :meth:`make` give
    the friendly error for an unknown name.

    Parameters
    ----------
    family : str
        What the entries are, for messages ("controller", "target motion").
    error : type of Exception, optional
        Raised for an unknown name (default
        :class:`~frontview.errors.UnknownNameError`, a ``ValueError``).

    Examples
    --------
    >>> shapes: Registry[object] = Registry("shape")
    >>> @shapes.register
    ... class Circle:
    ...     name = "circle"
    >>> shapes.names()
    ('circle',)
    >>> shapes.lookup("circel")
    Traceback (most recent call last):
    ...
    frontview.errors.UnknownNameError: unknown shape 'circel'; did you mean 'circle'? (choose ...
    """

    def __init__(self, family: str, *, error: type[Exception] = UnknownNameError) -> None:
        self.family = family
        self.error = error
        self._classes: dict[str, type[T]] = {}

    def register(self, cls: C) -> C:
        """Class decorator: add ``cls`` under ``cls.name``."""
        name = getattr(cls, "name", "")
        if not name:
            raise ParameterError(f"{cls.__name__} needs a non-empty class attribute 'name'")
        existing = self._classes.get(name)
        if existing is not None and existing is not cls:
            article = "an" if self.family[:1] in "aeiou" else "a"
            raise ParameterError(
                f"{article} {self.family} named {name!r} is already registered")
        self._classes[name] = cls
        return cls

    def names(self) -> tuple[str, ...]:
        """The registered names, sorted."""
        return tuple(sorted(self._classes))

    def lookup(self, name: str) -> type[T]:
        """The class registered as ``name``; an unknown name raises ``self.error``."""
        try:
            return self._classes[name]
        except (KeyError, TypeError):
            close = difflib.get_close_matches(str(name), list(self._classes), n=1)
            hint = f"; did you mean {close[0]!r}?" if close else ""
            raise self.error(
                f"unknown {self.family} {name!r}{hint} (choose from {', '.join(self.names())})"
            ) from None

    def make(self, name: str, **params: Any) -> T:
        """Build the class registered as ``name`` with ``params``."""
        return self.lookup(name)(**params)

    def __getitem__(self, name: str) -> type[T]:
        return self._classes[name]

    def __contains__(self, name: object) -> bool:
        return name in self._classes

    def __iter__(self) -> Iterator[str]:
        return iter(self.names())

    def __len__(self) -> int:
        return len(self._classes)

    def __repr__(self) -> str:
        return f"Registry({self.family!r}: {', '.join(self.names())})"
