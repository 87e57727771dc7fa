#!/usr/bin/python3
"""Makes the TorchScript feature models and expected outputs of torchscript_extractor_test.

Usage (Debian's python3 with python3-torch; deterministic, rerun only to change the fixture):
  /usr/bin/python3 tools/make_torchscript_fixture.py [--out tests/data/torchscript]

Writes to the output folder:
  tiny_features.pt           a tiny SuperPoint-like module with VT&R3's LearnedFeatureExtractor
                             interface: forward(image [1, 3, H, W] RGB in [0, 1]) returns
                             (keypoints [1, 2, N] pixels, descriptors [1, 16, H/4, W/4],
                             scores [1, 1, H/4, W/4] in (0, 1)). Keypoints: one per 8x8 cell (the
                             cell's centre moved by a learned offset of up to 3.5 pixels), then two
                             outside the image that the extractor must drop.
  tiny_features_expected.txt what the extractor must give on the 64x48 test image
                             pixel (x, y, c) = (x * 7 + y * 13 + c * 50) % 256: a line
                             "N C" (the keypoints inside the image, the channels), then per keypoint
                             in the module's order "u v score d0 d1 d2 d3": the descriptors and
                             scores sampled at the keypoint as the paper does (the map resized to
                             the image's size, bilinear, corners not aligned, then grid_sample at
                             2 u / (W - 1) - 1, zero padding, corners not aligned), descriptors
                             minus their channel mean, over their unbiased channel deviation, over
                             sqrt(C - 1); d0..d3 their first 4 values.
  bad_outputs.pt             a module whose forward returns two tensors, not three.
  bad_keypoints.pt           a module that fails by the image's width: 64 gives keypoints
                             [1, 3, N]; 32 gives a NaN keypoint; any other width raises.
"""

import argparse
import math
import os
from typing import Tuple

import torch
import torch.nn.functional as F
from torch import nn

WIDTH, HEIGHT = 64, 48


class TinyFeatures(nn.Module):
    """Conv, ReLU, two 2x2 average pools: descriptor, score and keypoint-offset heads on top."""

    def __init__(self):
        super().__init__()
        self.features = nn.Conv2d(3, 8, 3, padding=1)
        self.descriptor = nn.Conv2d(8, 16, 1)
        self.score = nn.Conv2d(8, 1, 1)
        self.offset = nn.Conv2d(8, 2, 1)

    def forward(self, image: torch.Tensor) -> Tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        x = F.avg_pool2d(F.avg_pool2d(F.relu(self.features(image)), 2), 2)  # H/4 x W/4
        descriptors = self.descriptor(x)
        scores = torch.sigmoid(self.score(x))
        # One keypoint per 8x8 cell: its centre plus an offset within the cell.
        cells = F.avg_pool2d(x, 2)
        offset = 3.5 * torch.tanh(self.offset(cells))  # [1, 2, H/8, W/8]
        rows, cols = cells.shape[2], cells.shape[3]
        v = torch.arange(rows, dtype=torch.float32).view(rows, 1).expand(rows, cols)
        u = torch.arange(cols, dtype=torch.float32).view(1, cols).expand(rows, cols)
        centres = torch.stack([u, v]).unsqueeze(0) * 8.0 + 3.5
        keypoints = (centres + offset).flatten(2)
        # Two keypoints outside the image (left of it, below it), which the extractor drops.
        outside = torch.tensor([[[-2.0, 10.0], [10.0, image.shape[2] + 3.0]]])
        return torch.cat([keypoints, outside], 2), descriptors, scores


class BadOutputs(nn.Module):
    def forward(self, image: torch.Tensor) -> Tuple[torch.Tensor, torch.Tensor]:
        return image.mean(1, keepdim=True), image


class BadKeypoints(nn.Module):
    def forward(self, image: torch.Tensor) -> Tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
        width = image.shape[3]
        maps = image.mean(1, keepdim=True)
        if width == 64:
            return torch.zeros(1, 3, 4), image, maps
        if width == 32:
            return torch.tensor([[[1.0, float("nan")], [2.0, 3.0]]]), image, maps
        raise RuntimeError("bad_keypoints: no keypoints for this width")


def test_image() -> torch.Tensor:
    """The 64x48 test image, [1, 3, H, W] in [0, 1]: pixel (x, y, c) = (x 7 + y 13 + c 50) % 256."""
    y = torch.arange(HEIGHT).view(1, HEIGHT, 1)
    x = torch.arange(WIDTH).view(1, 1, WIDTH)
    c = torch.arange(3).view(3, 1, 1)
    return ((x * 7 + y * 13 + c * 50) % 256).float().unsqueeze(0) / 255.0


def reference_sample(dense: torch.Tensor, keypoints: torch.Tensor) -> torch.Tensor:
    """`dense` [1, C, h, w] at keypoints [1, 2, N] as the paper samples: returns [1, C, N]."""
    full = F.interpolate(dense, size=(HEIGHT, WIDTH), mode="bilinear", align_corners=False)
    u = keypoints[:, 0] * 2.0 / (WIDTH - 1) - 1.0
    v = keypoints[:, 1] * 2.0 / (HEIGHT - 1) - 1.0
    grid = torch.stack([u, v], -1).unsqueeze(1)  # [1, 1, N, 2]
    return F.grid_sample(full, grid, mode="bilinear", padding_mode="zeros",
                         align_corners=False)[:, :, 0]


def expected_lines(module: nn.Module) -> list:
    keypoints, descriptors, scores = module(test_image())
    u, v = keypoints[0, 0], keypoints[0, 1]
    inside = (u > -0.5) & (u < WIDTH - 0.5) & (v > -0.5) & (v < HEIGHT - 0.5)
    keypoints = keypoints[:, :, inside]
    channels = descriptors.shape[1]
    sampled = reference_sample(descriptors, keypoints)
    normalised = (sampled - sampled.mean(1, keepdim=True)) / sampled.std(1, keepdim=True)
    normalised = normalised / math.sqrt(channels - 1)
    score = reference_sample(scores, keypoints)[0, 0]
    lines = [f"{keypoints.shape[2]} {channels}"]
    for i in range(keypoints.shape[2]):
        values = [keypoints[0, 0, i], keypoints[0, 1, i], score[i]] + list(normalised[0, :4, i])
        lines.append(" ".join(f"{float(value):.9g}" for value in values))
    return lines


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    here = os.path.dirname(os.path.abspath(__file__))
    parser.add_argument("--out", default=os.path.join(here, "..", "tests", "data", "torchscript"))
    out = parser.parse_args().out
    os.makedirs(out, exist_ok=True)
    torch.manual_seed(7)
    tiny = torch.jit.script(TinyFeatures().eval())
    tiny.save(os.path.join(out, "tiny_features.pt"))
    torch.jit.script(BadOutputs()).save(os.path.join(out, "bad_outputs.pt"))
    torch.jit.script(BadKeypoints()).save(os.path.join(out, "bad_keypoints.pt"))
    with torch.no_grad():
        lines = expected_lines(tiny)
    with open(os.path.join(out, "tiny_features_expected.txt"), "w") as expected:
        expected.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
