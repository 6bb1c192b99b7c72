"""Shared plumbing of the subcommands: one-line errors, JSON output, file loading."""

import json
import math
import sys
from typing import Any


class CliError(Exception):
    """Bad input to a command: printed as one line on stderr, exit status 2."""


def _finite(value: Any) -> Any:
    """Replace non-finite floats (recursively) by None so the output is strict JSON."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, dict):
        return {key: _finite(item) for key, item in value.items()}
    if isinstance(value, (list, tuple)):
        return [_finite(item) for item in value]
    return value


def print_json(data: dict) -> None:
    """Write ``data`` to stdout as strict JSON (NaN and inf become null)."""
    json.dump(_finite(data), sys.stdout, indent=2, allow_nan=False)
    sys.stdout.write('\n')
