"""What every command shares: the exit codes and printing to stdout."""

from __future__ import annotations

import os
import sys

__all__ = ["EXIT_INPUT", "EXIT_INTERNAL", "EXIT_OK", "emit"]

EXIT_OK, EXIT_INTERNAL, EXIT_INPUT = 0, 1, 2


def emit(text: str) -> None:
    """Print to stdout; a reader that closed the pipe (``| head``) is not an error."""
    try:
        print(text, flush=True)
    except BrokenPipeError:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())  # no second error when Python flushes at exit
