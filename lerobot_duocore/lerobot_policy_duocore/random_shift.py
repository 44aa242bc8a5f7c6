"""Random-shift image augmentation (DrQ: Kostrikov, Yarats and Fergus, 2020; Diffusion Policy's random crop).

Each image of a batch is translated by its own integer offset (dx, dy), drawn uniformly from
[-pad, pad]^2, its border pixels repeated into the uncovered edge (replicate padding by `pad`, then a
random crop back to the input size). Relative positions inside an image, such as an object's offset
from the gripper fingers in a wrist view, are unchanged; absolute pixel positions of the background
are not, so a policy cannot tell its few demonstrations apart by where the floor's pattern lies.
"""

from __future__ import annotations

import torch
import torch.nn.functional as F
from torch import Tensor


def random_shift(images: Tensor, pad: int, generator: torch.Generator | None = None) -> Tensor:
    """(N, C, H, W) -> (N, C, H, W): out[n, :, i, j] = padded[n, :, i + pad + dy_n, j + pad + dx_n],
    the images replicate-padded by `pad`; integer dx_n, dy_n uniform in [-pad, pad]. pad 0: unchanged."""
    if pad < 0:
        raise ValueError(f"pad must be >= 0 pixels, got {pad}")
    if pad == 0:
        return images
    n, _, height, width = images.shape
    padded = F.pad(images, (pad, pad, pad, pad), mode="replicate")
    shifts = torch.randint(0, 2 * pad + 1, (n, 2), generator=generator, device=images.device)
    rows = (torch.arange(height, device=images.device)[None, :] + shifts[:, 1:2])  # (N, H)
    cols = (torch.arange(width, device=images.device)[None, :] + shifts[:, 0:1])  # (N, W)
    index = rows[:, :, None] * (width + 2 * pad) + cols[:, None, :]  # (N, H, W) into the padded image
    flat = padded.flatten(2)  # (N, C, (H + 2 pad)(W + 2 pad))
    out = flat.gather(2, index.flatten(1)[:, None].expand(-1, flat.shape[1], -1))
    return out.view_as(images)
