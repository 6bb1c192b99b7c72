"""
The package's YAML and JSON input files, read with bounds on size and depth (pure Python).

Numbers are read as numbers: PyYAML follows YAML 1.1, where ``1e3`` and ``1.0e300`` (an exponent
without a sign) are strings; YAML 1.2 and JSON read them as numbers, and so does
:func:`read_document`.
"""

import json
from pathlib import Path
import re
from typing import Union

import yaml

#: Largest input file in bytes (a support set of 1000 supports takes about 70 kB).
MAX_FILE_BYTES = 1 << 20


class _Loader(yaml.SafeLoader):
    """yaml.SafeLoader that also reads YAML 1.2 floats with an unsigned exponent."""


_Loader.add_implicit_resolver(
    'tag:yaml.org,2002:float',
    re.compile(r'^[-+]?(?:[0-9][0-9_]*(?:\.[0-9_]*)?|\.[0-9_]+)[eE][-+]?[0-9]+$'),
    list('-+0123456789.'))


def read_document(path: Union[str, Path]) -> object:
    """
    Read a file as JSON (``.json``) or YAML (anything else).

    :param path: the file
    :return: the parsed document (dicts, lists, numbers, strings, None)
    :raises ValueError: for a file that cannot be read, is larger than :data:`MAX_FILE_BYTES`,
        is not valid JSON/YAML or is nested too deeply to parse; the message names the file
    """
    file = Path(path)
    kind = 'JSON' if file.suffix.lower() == '.json' else 'YAML'
    try:
        size = file.stat().st_size
        if size > MAX_FILE_BYTES:
            raise ValueError(f'{file}: {size} bytes, larger than the {MAX_FILE_BYTES} bytes an '
                             'input file may have')
        text = file.read_text(encoding='utf-8')
    except OSError as exc:
        raise ValueError(f'cannot read {file}: {exc.strerror or exc}') from None
    except UnicodeDecodeError as exc:
        raise ValueError(f'{file}: not UTF-8 text ({exc.reason} at byte {exc.start})') from None
    try:
        return json.loads(text) if kind == 'JSON' else yaml.load(text, Loader=_Loader)
    except (json.JSONDecodeError, yaml.YAMLError) as exc:
        raise ValueError(f'{file}: not valid {kind}: {" ".join(str(exc).split())}') from None
    except RecursionError:
        raise ValueError(f'{file}: not valid {kind}: nested too deeply to read') from None
