"""The CLI's linearization JSON as the Python package returns it (maarco._shape).

Embedded in the extension module (`bindings/python/src/linear.rs`): matrices become
NumPy arrays, and the main results are put on top (`A`, `B`, `state_names`,
`input_names`, `eigenvalues`).
"""

import json

import numpy as np


def _arrays(block):
    if block is None:
        return None
    out = dict(block)
    out["A"] = np.array(block["A"], dtype=float)
    out["B"] = np.array(block["B"], dtype=float)
    return out


def linearization(text):
    d = json.loads(text)
    d["local"] = _arrays(d["local"])
    d["euler"] = _arrays(d["euler"])
    for key in ["q", "u", "input_values", "udot"]:
        d[key] = np.array(d[key], dtype=float)
    d["M"] = np.array(d["M"], dtype=float)
    modes = d["modes"]
    modes["eigenvalues"] = np.array([complex(re, im) for re, im in modes["eigenvalues"]])
    if "trim" in d:
        for key in ["u", "u0", "residual"]:
            d["trim"][key] = np.array(d["trim"][key], dtype=float)
    d["A"] = d["local"]["A"]
    d["B"] = d["local"]["B"]
    d["state_names"] = list(d["local"]["states"])
    d["input_names"] = list(d["inputs"])
    d["eigenvalues"] = modes["eigenvalues"]
    return d
