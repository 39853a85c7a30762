"""A convergence study over one parameter, on top of the sweep: errors against the finest value (or a reference)
and the observed orders between neighbours."""
import math

import numpy as np

from .scenario import Scenario
from .sweep import sweep


def _quantity_of(quantity):
    """A callable Result -> float or array: a callable, "history.<column>" (its last row), "result.<key>" (of
    result.json; "result.tip" the tip vector), or a history column name."""
    if callable(quantity):
        return quantity
    name = str(quantity)
    if name.startswith("result."):
        key = name[len("result."):]
        return lambda r: np.asarray(r.result[key], dtype=np.float64)
    column = name[len("history."):] if name.startswith("history.") else name
    return lambda r: float(r.history[column][-1])


def convergence(scenario, parameter, values, quantity, reference=None, store=None, client=None, progress=False,
                size=None):
    """Runs the scenario with ``parameter`` at each of ``values`` (one sweep) and compares ``quantity``.

    Returns a dict: values, quantities, errors (the norm of quantity minus the reference: the given one, else the
    last value's quantity, which is then left out), and orders, the observed order between neighbours
    log(e_k / e_k+1) / log(h_k / h_k+1) with h = size(value) (default: 1/value for element counts, i.e. a
    parameter ending in "elements", else value itself, as for a step or a tolerance).
    """
    if isinstance(scenario, str):
        scenario = Scenario.from_file(scenario)
    values = list(values)
    if len(values) < 2:
        raise ValueError("convergence: give at least two values")
    store = store or f"sweeps/convergence-{scenario.key}"
    result = sweep(scenario, cases=[{parameter: v} for v in values], store=store, client=client, progress=progress)
    failed = [r for r in result.records if r["status"] != "completed"]
    if failed:
        raise RuntimeError(f"convergence: {len(failed)} runs did not complete, the first: {failed[0]['error']}")
    extract = _quantity_of(quantity)
    quantities = [np.asarray(extract(result.result(k)), dtype=np.float64) for k in range(len(values))]
    if size is None:
        size = (lambda v: 1.0 / v) if parameter.endswith("elements") else (lambda v: float(v))
    if reference is None:
        reference, compared = quantities[-1], values[:-1]
    else:
        reference, compared = np.asarray(reference, dtype=np.float64), values
    errors = [float(np.linalg.norm(np.atleast_1d(q - reference))) for q in quantities[: len(compared)]]
    orders = []
    for k in range(len(compared) - 1):
        h0, h1 = size(compared[k]), size(compared[k + 1])
        e0, e1 = errors[k], errors[k + 1]
        orders.append(math.log(e0 / e1) / math.log(h0 / h1) if e0 > 0 and e1 > 0 else float("nan"))
    return {"values": values, "quantities": quantities, "errors": errors, "orders": orders, "store": result.store}
