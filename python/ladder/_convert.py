"""Python values as the engine's arguments: --set overrides, --sweep axes, configs."""

import math
import os
import re

# A bare TOML key (no quotes needed), as in instance.alpha_deg.
_BARE_KEY = re.compile(r"^[A-Za-z0-9_-]+$")


def toml_value(value):
    """The TOML text of a Python value: bool, int, float, str, list/tuple, dict (inline table)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        text = repr(value)
        return text if any(c in text for c in ".en") else text + ".0"
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    if isinstance(value, dict):
        parts = []
        for k, v in value.items():
            key = k if _BARE_KEY.match(k) else toml_value(k)
            parts.append(f"{key} = {toml_value(v)}")
        return "{" + ", ".join(parts) + "}"
    if hasattr(value, "item"):  # a numpy scalar
        return toml_value(value.item())
    raise TypeError(f"cannot give {type(value).__name__} {value!r} as a config value; give a "
                    "bool, int, float, str, list or dict")


def overrides(set):
    """--set arguments from None, a dict {key: value} or a list of "key=value" strings."""
    if set is None:
        return []
    if isinstance(set, dict):
        return [f"{k}={toml_value(v)}" for k, v in set.items()]
    if isinstance(set, str):
        return [set]
    return [str(s) for s in set]


def sweeps(sweep):
    """--sweep arguments from None, a dict {key: values} or a list of "KEY=VALUES" strings.

    In a dict, values are a list (each a TOML value: A,B,...) or a text as --sweep takes it
    ("1:90:1" is the range from 1 to 90 in steps of 1, inclusive).
    """
    if sweep is None:
        return []
    if isinstance(sweep, dict):
        out = []
        for key, values in sweep.items():
            if isinstance(values, str):
                out.append(f"{key}={values}")
            else:
                out.append(f"{key}=" + ",".join(toml_value(v) for v in values))
        return out
    if isinstance(sweep, str):
        return [sweep]
    return [str(s) for s in sweep]


def config_source(config):
    """(text, source name) of a config given as a path (str or os.PathLike) or as TOML text.

    A str is a path unless it holds a newline or an '=' and names no file: then it is the TOML
    text itself, and messages name it '<config>'.
    """
    if isinstance(config, os.PathLike):
        path = os.fspath(config)
    elif isinstance(config, str):
        if not os.path.isfile(config) and ("\n" in config or "=" in config):
            return config, "<config>"
        path = config
    else:
        raise TypeError(f"a config is a path or the TOML text, not {type(config).__name__}")
    return None, path


def plugin_path(path):
    """The plugin folders given as plugin_path: None, one folder, or a list of them."""
    if path is None:
        return []
    if isinstance(path, (str, os.PathLike)):
        return [os.fspath(path)]
    return [os.fspath(p) for p in path]
