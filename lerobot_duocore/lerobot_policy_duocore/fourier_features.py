"""Fourier features of the condition vectors (`input_frequencies`): centimetres resolvable in a metre.

Each normalized entry x (min-max over the dataset: [-1, 1]) enters its token's linear layer as

    phi(x) = [x, sin(2^k pi x), cos(2^k pi x) for k = 0 .. K-1]        (1 + 2K values per entry)

so the token can change fast with a small change of one entry: the finest period is 2^(1-K) normalized
units (K = 6: 1/32 of the range; StoreCatFood's cabinet distance spans about 0.75 m, so about 2.3 cm).
With the raw entries alone (K = 0) a network learns the input's smooth, low-frequency functions first
(Tancik et al., 2020, "Fourier features let networks learn high frequency functions"; Gorishniy et al.,
2022, periodic embeddings of numerical features).
"""

from __future__ import annotations

import math

import torch
from torch import Tensor


def fourier_width(entries: int, frequencies: int) -> int:
    """The length of `fourier_features` of `entries` values at `frequencies` octaves."""
    return entries * (1 + 2 * frequencies)


def fourier_features(x: Tensor, frequencies: int) -> Tensor:
    """(..., n) -> (..., n (1 + 2K)): x, then sin and cos of 2^k pi x for k < K = `frequencies`."""
    if frequencies == 0:
        return x
    scales = math.pi * 2.0 ** torch.arange(frequencies, device=x.device, dtype=x.dtype)
    angles = (x[..., None] * scales).flatten(-2)  # entry-major: x_0 at every octave, then x_1, ...
    return torch.cat([x, angles.sin(), angles.cos()], dim=-1)
