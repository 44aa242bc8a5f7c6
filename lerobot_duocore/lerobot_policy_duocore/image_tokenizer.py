"""ResNet-small image tokens (DuoCore-WB's vision encoder)."""

from __future__ import annotations

import torch
import torch.nn.functional as F
from torch import Tensor, nn
from torchvision.models.resnet import BasicBlock, conv1x1

from lerobot_policy_duocore.random_shift import random_shift


def resnet_small(use_group_norm: bool, width: int = 64) -> nn.Sequential:
    """The ResNet-18 layout without its pooling and classifier: a stem (7x7 convolution, stride 2, and
    a 3x3 max-pool, stride 2) and four stages of two basic residual blocks with `width`, 2, 4 and 8 x
    `width` channels (64-128-256-512 at 64, ResNet-18 itself; its FLOPs scale with width^2), stride
    32; randomly initialized as torchvision initializes ResNets: no weights are ever downloaded.
    GroupNorm (16 channels per group) replaces BatchNorm when `use_group_norm`."""
    norm = (lambda channels: nn.GroupNorm(channels // 16, channels)) if use_group_norm else nn.BatchNorm2d

    def stage(inplanes: int, planes: int, stride: int) -> nn.Sequential:
        downsample = None if stride == 1 and inplanes == planes else \
            nn.Sequential(conv1x1(inplanes, planes, stride), norm(planes))
        return nn.Sequential(BasicBlock(inplanes, planes, stride, downsample, norm_layer=norm),
                             BasicBlock(planes, planes, norm_layer=norm))

    net = nn.Sequential(
        nn.Conv2d(3, width, kernel_size=7, stride=2, padding=3, bias=False),
        norm(width),
        nn.ReLU(inplace=True),
        nn.MaxPool2d(kernel_size=3, stride=2, padding=1),
        *(stage(width * 2 ** max(i - 1, 0), width * 2**i, 1 if i == 0 else 2) for i in range(4)),
    )
    for module in net.modules():
        if isinstance(module, nn.Conv2d):
            nn.init.kaiming_normal_(module.weight, mode="fan_out", nonlinearity="relu")
        elif isinstance(module, (nn.BatchNorm2d, nn.GroupNorm)):
            nn.init.ones_(module.weight)
            nn.init.zeros_(module.bias)
    return net


class ImageTokenizer(nn.Module):
    """(N, 3, H, W) normalized images -> (N, ceil(H/32) * ceil(W/32), dim) patch tokens.

    The backbone's (8 x `width`)-channel feature map is projected to `dim` by a 1x1 convolution and
    flattened row-major, one token per cell (224x224 -> 7x7 -> 49 tokens).

    Args:
        dim: token width.
        image_size: square size images are resized to first (None: unchanged).
        use_group_norm, width: see `resnet_small`.
        shift: in training, each resized image is shifted by up to this many pixels (`random_shift`).
    """

    def __init__(self, dim: int, image_size: int | None, use_group_norm: bool, width: int = 64, shift: int = 0):
        super().__init__()
        self.image_size, self.shift = image_size, shift
        self.backbone = resnet_small(use_group_norm, width)
        self.project = nn.Conv2d(8 * width, dim, kernel_size=1)

    def forward(self, images: Tensor) -> Tensor:
        if self.image_size is not None and images.shape[-2:] != (self.image_size, self.image_size):
            images = F.interpolate(
                images, size=(self.image_size,) * 2, mode="bilinear", antialias=True, align_corners=False
            )
        if self.training:
            images = random_shift(images, self.shift)
        # A channels-last input makes every convolution run channels-last (~1.3x faster on CPU here);
        # the weights stay contiguous, as checkpoints and optimizer states need.
        features = self.project(self.backbone(images.contiguous(memory_format=torch.channels_last)))
        return features.flatten(2).transpose(1, 2).contiguous()
