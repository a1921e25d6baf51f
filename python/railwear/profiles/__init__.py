"""Wheel and rail profiles: the profile type, built-in standard profiles, profile files.

- :class:`Profile` (:mod:`railwear.profiles.profile`): points ``(y, z)`` in metres with a
  documented orientation, a C2 spline, curvature, arc length, resampling and a Gaussian
  smoothing filter.
- :func:`load` and :func:`available` (:mod:`railwear.profiles.standard`): S1002 and 60E1
  (alias UIC60) generated from their published definitions, and the LMA wheel from
  public points checked against its published shape. CHN60 has no published definition
  available; ``load`` says so.
- :func:`read` and :func:`write` (:mod:`railwear.profiles.formats`): SIMPACK ``.prw`` /
  ``.prr``, MiniProf ``.whl`` / ``.ban`` and railwear ``.csv``, chosen by suffix.

The default pairing, and the sign of curvature (convex is negative):

>>> from railwear import profiles
>>> wheel, rail = profiles.load("S1002"), profiles.load("60E1")
>>> round(rail.curvature(0.0), 4)  # the R300 crown
-3.3333
"""

from __future__ import annotations

import os

from railwear.errors import ProfileError
from railwear.profiles.formats import SUFFIXES, read, write
from railwear.profiles.profile import Profile
from railwear.profiles.standard import available, known, load

__all__ = ["Profile", "available", "load", "names_a_file", "read", "resolve", "write"]


def resolve(spec: str | os.PathLike[str]) -> Profile:
    """Return the profile ``spec`` names: a built-in (:func:`load`) or a file (:func:`read`).

    A ``spec`` with a profile file suffix (``.prw``, ``.prr``, ``.whl``, ``.ban``,
    ``.csv``) or a directory part is a file; anything else a built-in name.

    Raises
    ------
    ProfileError
        For an unknown built-in, a missing or malformed file (naming the file and line).

    """
    text = os.fspath(spec)
    if names_a_file(text):
        return read(text)
    if known(text):
        return load(text)
    if os.path.isfile(text):
        raise ProfileError(
            f"{text} is a file, but {os.path.splitext(text)[1] or 'no suffix'!s} is not a "
            f"profile format: the suffix says the format ({', '.join(SUFFIXES)})",
            path=text,
        )
    raise ProfileError(
        f"unknown profile {text!r}; available: {', '.join(available())} (alias UIC60), or a "
        f"profile file ({', '.join(SUFFIXES)})",
        path=text,
    )


def names_a_file(spec: str | os.PathLike[str]) -> bool:
    """Whether :func:`resolve` reads ``spec`` as a file (a profile suffix or a folder)."""
    text = os.fspath(spec)
    return os.path.splitext(text)[1].lower() in SUFFIXES or bool(os.path.dirname(text))
