"""The checks every batch call that writes into a caller's dict of arrays (out=) must pass
(docs/design.md §3): each wrong out is refused with a one-line InvalidArgument naming it,
before anything is written."""
from __future__ import annotations

import re
from typing import Callable

import numpy as np
import pytest

import pi2kcca


def one_line_error(call: Callable[[], object], needle: str) -> None:
    with pytest.raises(pi2kcca.InvalidArgument, match=needle) as error:
        call()
    assert "\n" not in str(error.value)


def shape_text(shape: tuple[int, ...]) -> str:
    return re.escape(str(tuple(shape)))


def listed(keys: list[str]) -> str:
    return ", ".join(keys[:-1]) + " and " + keys[-1]


def check_bad_out_dicts(call: Callable[[dict], object], shapes: dict[str, tuple[int, ...]], name: str) -> None:
    """`call(out)` runs the batch call into `out`; `shapes` gives its result arrays' shapes in
    the call's order; `name` is the call's name as its error gives it."""
    keys = list(shapes)
    good = {key: np.zeros(shape) for key, shape in shapes.items()}
    first, last = keys[0], keys[-1]
    one_line_error(lambda: call(list(good.values())),
                   rf"out must be a dict of {listed(keys)} arrays \(as {name} returns it\), got list")
    one_line_error(lambda: call({key: good[key] for key in keys[:-1]}), f"out has no '{last}' array")
    for key in (first, last):
        shape = shapes[key]
        wrong = shape[:-1] + (shape[-1] + 1,)
        one_line_error(lambda: call({**good, key: np.zeros(wrong)}),
                       rf"out\['{key}'\] has shape {shape_text(wrong)}, expected {shape_text(shape)}")
        one_line_error(lambda: call({**good, key: np.zeros(shape, dtype=np.float32)}),
                       rf"out\['{key}'\] has dtype float32, expected float64")
        one_line_error(lambda: call({**good, key: np.zeros(shape[::-1]).T}), rf"out\['{key}'\] is not C-contiguous")
        read_only = np.zeros(shape)
        read_only.flags.writeable = False
        one_line_error(lambda: call({**good, key: read_only}), rf"out\['{key}'\] is read-only")
        one_line_error(lambda: call({**good, key: [0.0]}), rf"out\['{key}'\] must be a numpy array, got list")
    # Two arrays over one buffer: the later one named, against the earlier.
    size = max(np.prod(shapes[first]), np.prod(shapes[last]))
    buffer = np.zeros(int(size))
    shared = {**good, first: buffer[:np.prod(shapes[first])].reshape(shapes[first]),
              last: buffer[:np.prod(shapes[last])].reshape(shapes[last])}
    one_line_error(lambda: call(shared), rf"out\['{last}'\] shares memory with out\['{first}'\]")
    # Nothing was written by any refused call.
    for key in keys:
        np.testing.assert_array_equal(good[key], 0.0)
    np.testing.assert_array_equal(buffer, 0.0)
