"""Python values as TOML values (the overrides' text; the compiled reader parses and checks them)."""
import json
import math


def toml_value(value):
    """The TOML text of a bool, int, float, str, list or dict (an inline table) of those."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        return repr(value)  # the shortest text that reads back as the same double
    if isinstance(value, str):
        return json.dumps(value)  # a TOML basic string
    if isinstance(value, dict):
        return "{" + ", ".join(f"{json.dumps(str(k))} = {toml_value(v)}" for k, v in value.items()) + "}"
    if isinstance(value, (list, tuple)):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    if hasattr(value, "item"):  # a numpy scalar
        return toml_value(value.item())
    if hasattr(value, "tolist"):  # a numpy array
        return toml_value(value.tolist())
    raise TypeError(f"an override's value must be a bool, number, string, list or dict, got {type(value).__name__}")


def toml_document(tables):
    """A TOML document of a dict of tables (dict values) and arrays of tables (lists of dicts)."""
    lines = []
    for name, value in tables.items():
        if isinstance(value, dict):
            lines.append(f"[{name}]")
            lines += [f"{json.dumps(str(k))} = {toml_value(v)}" for k, v in value.items()]
        elif isinstance(value, (list, tuple)) and value and all(isinstance(v, dict) for v in value):
            for item in value:
                lines.append(f"[[{name}]]")
                lines += [f"{json.dumps(str(k))} = {toml_value(v)}" for k, v in item.items()]
        else:
            lines.insert(0, f"{json.dumps(str(name))} = {toml_value(value)}")
        lines.append("")
    return "\n".join(lines)
