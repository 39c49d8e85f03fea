"""Scenes as dicts: Scene.from_dict, Scene.to_dict and Scene.replace.

A dict goes through the scene file's own loader (study/scene_io.h) as TOML
text, so it is validated exactly like a scene file and its errors name the
dotted key ("<dict>: tapping.mc_sweeps = -1 must be >= 0"). Writing the TOML
is all that is done here.
"""

import json
import math
import re
import tomllib

from ._silo import Scene


def _toml_value(value, key):
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)  # a JSON string (\" \\ \n \uXXXX escapes) is a TOML basic string
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(_toml_value(v, key) for v in value) + "]"
    if hasattr(value, "tolist"):  # NumPy scalars and arrays
        return _toml_value(value.tolist(), key)
    raise ValueError(f"<dict>: key '{key}': {type(value).__name__} is not a scene value "
                     "(bool, int, float, str or a list of them)")


def _toml_key(key):
    return key if re.fullmatch(r"[A-Za-z0-9_-]+", key) else json.dumps(key)


def _toml_text(scene):
    if not hasattr(scene, "items"):
        raise ValueError(f"<dict>: expected a dict of sections, got {type(scene).__name__}")
    lines = []
    for section, keys in scene.items():
        if not isinstance(section, str):
            raise ValueError(f"<dict>: section name {section!r} is not a str")
        if not hasattr(keys, "items"):
            raise ValueError(f"<dict>: section '{section}' must be a dict of keys, got {type(keys).__name__}")
        lines.append(f"[{_toml_key(section)}]")
        for key, value in keys.items():
            if not isinstance(key, str):
                raise ValueError(f"<dict>: key {key!r} of section '{section}' is not a str")
            lines.append(f"{_toml_key(key)} = {_toml_value(value, section + '.' + key)}")
    return "\n".join(lines) + "\n"


def from_dict(scene, source="<dict>"):
    """A scene from a dict of sections, {"container": {"width": 24.78, ...}, ...}.

    The keys are those of the scene file (docs/run.md); absent keys take their
    defaults. Raises ValueError naming the key, as for a scene file.
    """
    return Scene.from_toml(_toml_text(scene), source)


def to_dict(self):
    """The scene as a dict of sections, every key written out (defaults included)."""
    return tomllib.loads(self.to_toml())


def replace(self, changes):
    """A new scene with some keys changed: scene.replace({"tapping": {"production_taps": 50}}).

    Sections are merged key by key; a section set to None is removed (e.g.
    {"analysis": None}: no density maps). The result is validated like a
    scene file.
    """
    if not hasattr(changes, "items"):
        raise ValueError(f"changes: expected a dict of sections, got {type(changes).__name__}")
    merged = self.to_dict()
    for section, keys in changes.items():
        if keys is None:
            merged.pop(section, None)
        elif hasattr(keys, "items") and hasattr(merged.get(section), "items"):
            merged[section] = {**merged[section], **keys}
        else:
            merged[section] = keys
    return from_dict(merged, "<replace>")


Scene.from_dict = staticmethod(from_dict)
Scene.to_dict = to_dict
Scene.replace = replace
