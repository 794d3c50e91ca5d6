"""The metrics' self-descriptions, from the C++ metric_specs() (metrics/include/pcdist/metrics/metric_spec.hpp)."""
import inspect

from . import _pcdist

_SPECS = {s["name"]: s for s in _pcdist.metric_specs()}


def metric_names():
    """Every metric name, in the C++ list's (report) order: ['cd', 'hd', 'emd', 'emd_exact', 'sinkhorn', 'swd', 'sgw']."""
    return list(_SPECS)


def default_metric_names():
    """The metrics of the CLI's "all" (every metric but the validation tool emd_exact)."""
    return [name for name, s in _SPECS.items() if s["in_default_set"]]


def _number_text(v):
    return str(int(v)) if float(v).is_integer() else repr(v)


def _range_text(o):
    parts = []
    if o["minimum"] is not None:
        parts.append(f"{'>' if o['minimum_exclusive'] else '>='} {_number_text(o['minimum'])}")
    if o["maximum"] is not None:
        parts.append(f"{'<' if o['maximum_exclusive'] else '<='} {_number_text(o['maximum'])}")
    if o["choices"]:
        parts.append("one of " + ", ".join(str(c) for c in o["choices"]))
    return " and ".join(parts) or None


def metric_info(name):
    """The spec of metric `name` as a dict: name, title, definition, equal_sizes (needs #x == #y), weights
    ("general": any per-point weights, "uniform": equal weights only, "none": refused),
    in_default_set, and options {option: {type ('boolean'|'integer'|'real'|'choice'), default, help,
    range (text, or None), minimum, maximum, minimum_exclusive, maximum_exclusive, choices, cli_flag}}.
    Raises ValueError for an unknown name."""
    spec = _spec(name)
    info = {k: v for k, v in spec.items() if k != "options"}
    info["options"] = {o["name"]: {**{k: v for k, v in o.items() if k != "name"}, "range": _range_text(o)}
                       for o in spec["options"]}
    return info


def _spec(name):
    try:
        return _SPECS[name]
    except (KeyError, TypeError):
        raise ValueError(f"pcdist: unknown metric {name!r} (known: {', '.join(_SPECS)})") from None


def options_doc(name):
    """One line per option of metric `name`, for docstrings."""
    lines = []
    for option, o in metric_info(name)["options"].items():
        extra = f"; {o['range']}" if o["range"] else ""
        lines.append(f"    {option} ({o['type']}, default {o['default']!r}{extra}): {o['help']}")
    return "\n".join(lines) if lines else "    (none)"


_ANNOTATIONS = {"boolean": bool, "integer": int, "real": float, "choice": str}


def with_option_signature(function, names):
    """Gives `function` (which takes **options) the signature help() and IDEs show: its own parameters, then
    every option of the metrics `names` as a typed keyword with the spec's default (the C++ spec still
    checks them). Returns the function."""
    own = [p for p in inspect.signature(function).parameters.values() if p.kind != inspect.Parameter.VAR_KEYWORD]
    seen = {p.name for p in own}
    options = []
    for name in names:
        for option, o in metric_info(name)["options"].items():
            if option not in seen:
                seen.add(option)
                options.append(inspect.Parameter(option, inspect.Parameter.KEYWORD_ONLY, default=o["default"],
                                                 annotation=_ANNOTATIONS.get(o["type"], inspect.Parameter.empty)))
    function.__signature__ = inspect.Signature(own + options)
    return function
