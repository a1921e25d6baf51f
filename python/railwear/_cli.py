"""What every ``railwear`` command shares: its parser, option checks and error lines.

A user's mistake ends in one line on stderr that names the option as typed and what it
accepts, with exit status 2, before any work starts; never in a traceback. The values
are checked where the API checks them (``Cycle.validate``, ``run_cycle``), and
:func:`error_line` names the option in the API's message.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Mapping
from typing import NoReturn

from railwear.errors import RailwearError

#: Exit status of a usage error (as argparse's).
USAGE = 2


class Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line on stderr (exit status 2)."""

    def error(self, message: str) -> NoReturn:
        """Print ``prog: error: message`` and the way to the help, then exit 2."""
        self.exit(USAGE, f"{self.prog}: error: {message} (see `{self.prog} --help`)\n")


class HelpFormatter(argparse.RawDescriptionHelpFormatter):
    """Descriptions as written (paragraphs kept), defaults shown where they help."""


def fail(prog: str, message: str) -> int:
    """Print one error line for ``prog`` on stderr and return the usage exit status."""
    print(f"{prog}: error: {message}", file=sys.stderr)
    return USAGE


def error_line(exc: RailwearError, options: Mapping[str, str]) -> str:
    """Return the message of ``exc`` with its field named as the option the user typed.

    ``options`` maps the API's field names (``flange_back``) to the options
    (``--flange-back``); every ```field``` in the message becomes its option, and an
    error whose ``argument`` is one of them but whose message does not name it gets the
    option in front.
    """
    text = str(exc)
    for field, option in options.items():
        text = text.replace(f"`{field}`", option)
    argument = getattr(exc, "argument", None)
    if isinstance(argument, str) and argument in options and options[argument] not in text:
        text = f"{options[argument]}: {text}"
    return " ".join(text.split())


def positive_int(text: str) -> int:
    """Parse a whole number >= 1 (argparse ``type``)."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"{value} must be >= 1")
    return value
