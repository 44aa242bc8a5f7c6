"""ResNet-small image tokens (DuoCore-WB's vision encoder)."""

from __future__ import annotations

import torch
import torch.nn.functional as F
import torchvision
from torch import Tensor, nn

from lerobot_policy_duocore.configuration_duocore import BACKBONE_CHANNELS


def resnet_small(use_group_norm: bool) -> nn.Sequential:
    """The ResNet-18 layout (a stem, then four stages of two basic residual blocks: 64-128-256-512
    channels, stride 32) without its pooling and classifier, randomly initialized: no weights are ever
    downloaded. GroupNorm (16 channels per group) replaces BatchNorm when `use_group_norm`."""
    norm = (lambda channels: nn.GroupNorm(channels // 16, channels)) if use_group_norm else None
    net = torchvision.models.resnet18(weights=None, norm_layer=norm)
    return nn.Sequential(
        net.conv1, net.bn1, net.relu, net.maxpool, net.layer1, net.layer2, net.layer3, net.layer4
    )


class ImageTokenizer(nn.Module):
    """(N, 3, H, W) normalized images -> (N, ceil(H/32) * ceil(W/32), dim) patch tokens.

    The 512-channel feature map is projected to `dim` by a 1x1 convolution and flattened row-major,
    one token per cell (224x224 -> 7x7 -> 49 tokens).

    Args:
        dim: token width.
        image_size: square size images are resized to first (None: unchanged).
        use_group_norm: see `resnet_small`.
    """

    def __init__(self, dim: int, image_size: int | None, use_group_norm: bool):
        super().__init__()
        self.image_size = image_size
        self.backbone = resnet_small(use_group_norm)
        self.project = nn.Conv2d(BACKBONE_CHANNELS, dim, kernel_size=1)

    def forward(self, images: Tensor) -> Tensor:
        if self.image_size is not None and images.shape[-2:] != (self.image_size, self.image_size):
            images = F.interpolate(
                images, size=(self.image_size,) * 2, mode="bilinear", antialias=True, align_corners=False
            )
        # A channels-last input makes every convolution run channels-last (~1.3x faster on CPU here);
        # the weights stay contiguous, as checkpoints and optimizer states need.
        features = self.project(self.backbone(images.contiguous(memory_format=torch.channels_last)))
        return features.flatten(2).transpose(1, 2).contiguous()
