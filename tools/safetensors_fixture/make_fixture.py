#!/usr/bin/env python3
"""Writes a centroidal-net weights file with numpy + safetensors only, using the tensor names
and metadata documented in centroidal-net/src/weights.rs, plus a fixed input batch and the
outputs computed here in numpy. centroidal-net/tests/python_fixture.rs loads all three and
checks that the Rust network reproduces the outputs to 1e-6.

Run once (see README.md); the outputs are committed under centroidal-net/tests/fixtures/.
"""
import json
import pathlib
import sys

import numpy as np
from safetensors.numpy import save_file

FEATURE_LAYOUT_VERSION = 1  # centroidal_net::FEATURE_LAYOUT_VERSION

OUT = pathlib.Path(sys.argv[1]) if len(sys.argv) > 1 else (
    pathlib.Path(__file__).resolve().parents[2] / "centroidal-net" / "tests" / "fixtures")

rng = np.random.default_rng(20210601)
input_dim = 23
layers = [(32, "softsign"), (128, "softsign"), (128, "relu"), (15, "linear")]

tensors = {}
fan_in = input_dim
weights = []
for i, (width, _) in enumerate(layers):
    bound = 1.0 / np.sqrt(fan_in)
    w = rng.uniform(-bound, bound, size=(width, fan_in)).astype(np.float32)  # (out, in)
    b = rng.uniform(-bound, bound, size=(width,)).astype(np.float32)
    tensors[f"layers.{i}.weight"] = w
    tensors[f"layers.{i}.bias"] = b
    weights.append((w, b))
    fan_in = width
input_mean = rng.normal(0.0, 1.0, size=input_dim)
input_std = rng.uniform(0.5, 2.0, size=input_dim)
output_mean = rng.normal(0.0, 1.0, size=15)
output_std = rng.uniform(0.5, 2.0, size=15)
tensors["input_mean"] = input_mean.astype(np.float64)
tensors["input_std"] = input_std.astype(np.float64)
tensors["output_mean"] = output_mean.astype(np.float64)
tensors["output_std"] = output_std.astype(np.float64)

metadata = {
    "format": "centroidal-net",
    "format_version": "1",
    "feature_layout_version": str(FEATURE_LAYOUT_VERSION),
    "architecture": json.dumps({
        "input_dim": input_dim,
        "layers": [{"width": w, "activation": a} for w, a in layers],
    }),
    "activations": ",".join(a for _, a in layers),
    "dtype": "F32",
}

x = rng.normal(0.0, 2.0, size=(16, input_dim))


def act(name, z):
    if name == "softsign":
        return z / (1.0 + np.abs(z))
    if name == "relu":
        return np.maximum(z, 0.0)
    if name == "tanh":
        return np.tanh(z)
    return z


# Reference forward pass in float64 on the float32 weights.
a = (x - input_mean) / input_std
for (w, b), (_, name) in zip(weights, layers):
    a = act(name, a @ w.astype(np.float64).T + b.astype(np.float64))
y = a * output_std + output_mean

OUT.mkdir(parents=True, exist_ok=True)
save_file(tensors, str(OUT / "python_weights.safetensors"), metadata=metadata)
np.save(OUT / "python_inputs.npy", x.astype(np.float64))
np.save(OUT / "python_outputs.npy", y.astype(np.float64))
print(f"wrote {OUT}: weights, inputs {x.shape}, outputs {y.shape}")
