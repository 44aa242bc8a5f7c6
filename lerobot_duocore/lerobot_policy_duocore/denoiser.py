"""The conditional action denoiser of DuoCore-WB: a transformer decoder over the noisy chunk."""

from __future__ import annotations

import math

import torch
import torch.nn.functional as F
from torch import Tensor, nn


def sinusoidal_embedding(positions: Tensor, dim: int) -> Tensor:
    """(...,) positions -> (..., dim) fixed sin/cos embedding (Vaswani et al., 2017), periods up to 1e4."""
    half = dim // 2
    frequencies = torch.exp(-math.log(10_000.0) * torch.arange(half, device=positions.device) / half)
    angles = positions.float()[..., None] * frequencies
    return torch.cat([angles.sin(), angles.cos()], dim=-1)


class DecoderLayer(nn.Module):
    """Pre-norm transformer decoder layer whose cross-attention keys and values are computed once per
    condition (`memory`) and reused for every denoising step of a chunk.

    x <- x + SelfAttn(LN(x));  x <- x + CrossAttn(LN(x), K_m, V_m);  x <- x + FFN(LN(x)).
    """

    def __init__(self, dim: int, n_heads: int, dim_feedforward: int, dropout: float):
        super().__init__()
        self.n_heads = n_heads
        self.dropout = dropout
        self.norm_self, self.norm_cross, self.norm_ff = (
            nn.LayerNorm(dim),
            nn.LayerNorm(dim),
            nn.LayerNorm(dim),
        )
        self.self_qkv, self.self_out = nn.Linear(dim, 3 * dim), nn.Linear(dim, dim)
        self.cross_q, self.cross_kv, self.cross_out = (
            nn.Linear(dim, dim),
            nn.Linear(dim, 2 * dim),
            nn.Linear(dim, dim),
        )
        self.ff = nn.Sequential(
            nn.Linear(dim, dim_feedforward), nn.GELU(), nn.Dropout(dropout), nn.Linear(dim_feedforward, dim)
        )
        self.drop = nn.Dropout(dropout)

    def _heads(self, x: Tensor) -> Tensor:
        """(B, T, dim) -> (B, heads, T, dim / heads)."""
        return x.unflatten(-1, (self.n_heads, -1)).transpose(1, 2)

    def _attend(self, q: Tensor, k: Tensor, v: Tensor) -> Tensor:
        p = self.dropout if self.training else 0.0
        return F.scaled_dot_product_attention(q, k, v, dropout_p=p).transpose(1, 2).flatten(2)

    def memory(self, condition: Tensor) -> tuple[Tensor, Tensor]:
        """Cross-attention keys and values of the (B, N, dim) condition tokens."""
        k, v = self.cross_kv(condition).chunk(2, dim=-1)
        return self._heads(k), self._heads(v)

    def forward(self, x: Tensor, memory: tuple[Tensor, Tensor]) -> Tensor:
        q, k, v = (self._heads(t) for t in self.self_qkv(self.norm_self(x)).chunk(3, dim=-1))
        x = x + self.drop(self.self_out(self._attend(q, k, v)))
        q = self._heads(self.cross_q(self.norm_cross(x)))
        x = x + self.drop(self.cross_out(self._attend(q, *memory)))
        return x + self.drop(self.ff(self.norm_ff(x)))


class ActionDenoiser(nn.Module):
    r"""Predicts the noise :math:`\epsilon` in a noisy action chunk, or the clean chunk (the config's
    `prediction_type`), given encoded condition tokens.

    query_i = W_in a_i + PE(i) + MLP(PE(k))  for chunk position i and diffusion step k;
    then `DecoderLayer`s (self-attention over the chunk, cross-attention to the condition tokens,
    feed-forward), a final LayerNorm and a linear map back to the action dimension.

    Args:
        action_dim: width of one action.
        chunk_size: actions per chunk.
        dim / n_heads / dim_feedforward / n_layers / dropout: transformer sizes.
    """

    def __init__(
        self,
        action_dim: int,
        chunk_size: int,
        dim: int,
        n_heads: int,
        dim_feedforward: int,
        n_layers: int,
        dropout: float,
    ):
        super().__init__()
        self.dim = dim
        self.action_in = nn.Linear(action_dim, dim)
        self.register_buffer(
            "chunk_positions", sinusoidal_embedding(torch.arange(chunk_size), dim), persistent=False
        )
        self.step_mlp = nn.Sequential(nn.Linear(dim, 4 * dim), nn.GELU(), nn.Linear(4 * dim, dim))
        self.layers = nn.ModuleList(
            DecoderLayer(dim, n_heads, dim_feedforward, dropout) for _ in range(n_layers)
        )
        self.norm = nn.LayerNorm(dim)
        self.action_out = nn.Linear(dim, action_dim)

    def memory(self, condition: Tensor) -> list[tuple[Tensor, Tensor]]:
        """Per-layer cross-attention keys and values of the condition, to reuse across denoising steps."""
        return [layer.memory(condition) for layer in self.layers]

    def forward(self, noisy_actions: Tensor, step: Tensor, memory: list[tuple[Tensor, Tensor]]) -> Tensor:
        """(B, T, A) noisy chunk, (B,) diffusion steps, `memory(condition)` -> (B, T, A) predicted noise."""
        step_embedding = self.step_mlp(sinusoidal_embedding(step, self.dim))
        x = (
            self.action_in(noisy_actions)
            + self.chunk_positions[: noisy_actions.shape[1]]
            + step_embedding[:, None]
        )
        for layer, layer_memory in zip(self.layers, memory, strict=True):
            x = layer(x, layer_memory)
        return self.action_out(self.norm(x))
