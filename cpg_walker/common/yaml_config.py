"""Reading the project's YAML files (scenarios, walker, CPG and supervisor configs): pure.

Two things PyYAML's safe loader does that a user does not expect are handled here:
- A number with an exponent but without a dot or an exponent sign (`1e9`, `1.0e9`) is a
  string in YAML 1.1; it is read as the number it is (as YAML 1.2 does).
- A file that is not UTF-8 text is refused with a clear error instead of a decoding
  traceback.
"""

from __future__ import annotations

import re
from pathlib import Path
from typing import Any

import yaml

from cpg_walker.common.errors import CpgWalkerError

__all__ = ['ConfigFileError', 'Loader', 'read_yaml']


class ConfigFileError(CpgWalkerError, ValueError):
    """A YAML file cannot be read (missing, not UTF-8, not YAML); the message names it."""


class Loader(yaml.SafeLoader):
    """yaml.SafeLoader that also reads `1e9`, `1.0e9`, `-2E3` as floats (YAML 1.2)."""


Loader.add_implicit_resolver(
    'tag:yaml.org,2002:float',
    re.compile(r'^[-+]?(?:\.[0-9]+|[0-9][0-9_]*(?:\.[0-9_]*)?)[eE][-+]?[0-9]+$'),
    list('-+0123456789.'))


def read_yaml(path: Path | str) -> Any:
    """The YAML document of a file (None for an empty one).

    Raises:
        ConfigFileError: the file cannot be read, is not UTF-8 text or not YAML; the message
            starts with the path.
    """
    path = Path(path)
    try:
        raw = path.read_bytes()
    except OSError as err:
        raise ConfigFileError(f'{path}: cannot read ({err.strerror or err})') from None
    try:
        text = raw.decode('utf-8')
    except UnicodeDecodeError as err:
        line = raw[:err.start].count(b'\n') + 1
        raise ConfigFileError(f'{path}: not UTF-8 text (byte 0x{raw[err.start]:02x} on line '
                              f'{line}); save it as UTF-8') from None
    try:
        return yaml.load(text, Loader=Loader)   # noqa: S506 - a SafeLoader subclass
    except yaml.YAMLError as err:
        raise ConfigFileError(f'{path}: not valid YAML ({err})') from None
