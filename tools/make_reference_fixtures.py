#!/usr/bin/env python3
"""Makes the parity fixtures of the learned features against the paper's reference code.

The reference is utiasASRL/deep_learned_visual_features (not part of vtrbench: pass a clone of
it). This script builds its UNet with random weights (first layer 4, batch-norm statistics from
a few training-mode passes, its two heads scaled), saves them as a training checkpoint like the
published ones, and runs the reference's own feature extraction
(extract_features.LearnedFeatureDetector) on the left and right images of a stereo pair. It writes, into OUT:

  weights.pth   {'epoch': 0, 'model_state_dict': ...}, as the reference's training saves it
                (in float16, to keep it small)
  outputs.pth   for each of left and right: the image (uint8, H x W x 3), its keypoints [2, N],
                descriptors [C, N] and scores [N], as the reference returns them (run in
                float64)

Run with Debian's python3-torch (1.13.1):
  /usr/bin/python3 tools/make_reference_fixtures.py --reference CLONE \
      --left LEFT.png --right RIGHT.png --out tests/data/reference_unet
The stereo pair in tests/data/reference_unet came from
  vtrbench render --scene campus --time 12:00 --at 30 --out DIR
shrunk to 256 x 192 by 2 x 2 averaging (--shrink 2).
"""

import argparse
import collections
import os
import sys
import types

import numpy as np
import torch
from PIL import Image


def import_reference(path):
    """The reference's detector class; its unet.py imports torchvision without using it."""
    sys.path.insert(0, path)
    try:
        import torchvision  # noqa: F401
    except ImportError:
        stub = types.ModuleType("torchvision")
        stub.transforms = types.ModuleType("torchvision.transforms")
        sys.modules["torchvision"] = stub
        sys.modules["torchvision.transforms"] = stub.transforms
    from extract_features import LearnedFeatureDetector
    from src.model.unet import UNet
    return LearnedFeatureDetector, UNet


def random_network(unet_class, width, height, image_width):
    """The reference UNet with seeded weights and batch-norm statistics of random images.

    A random network's keypoint logits and scores are nearly flat (keypoints within 0.006 px of
    their windows' centres, scores within 4e-4 of each other), which would let an extractor that
    ignored them pass. The two 1x1 heads are therefore scaled: keypoints then move up to 1.2 px
    from the centres and scores spread over 0.009. (A larger keypoint scale moves them further
    but makes the logits so large that float32's rounding alone moves the descriptors by 2e-4.)
    """
    torch.manual_seed(0)
    net = unet_class(3, 1, width)
    net.train()
    with torch.no_grad():
        for _ in range(3):
            net(torch.rand(2, 3, height, image_width) * 0.8 + 0.1)
        for head, scale in ((net.outc_pts, 1e3), (net.outc_score, 1e2)):
            head.conv.weight *= scale
            head.conv.bias *= scale
    return net


def load_image(path, shrink):
    image = np.asarray(Image.open(path).convert("RGB"), dtype=np.float64)
    h, w = image.shape[0] // shrink, image.shape[1] // shrink
    image = image[:h * shrink, :w * shrink].reshape(h, shrink, w, shrink, 3).mean(axis=(1, 3))
    return np.round(image).astype(np.uint8)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--reference", required=True, help="clone of deep_learned_visual_features")
    parser.add_argument("--left", required=True)
    parser.add_argument("--right", required=True)
    parser.add_argument("--out", required=True)
    parser.add_argument("--shrink", type=int, default=2)
    parser.add_argument("--width", type=int, default=4, help="first layer of the UNet")
    args = parser.parse_args()

    detector_class, unet_class = import_reference(os.path.abspath(args.reference))
    images = {side: load_image(getattr(args, side), args.shrink) for side in ("left", "right")}
    height, image_width = images["left"].shape[:2]
    os.makedirs(args.out, exist_ok=True)
    weights = os.path.join(args.out, "weights.pth")
    net = random_network(unet_class, args.width, height, image_width)
    # Stored in float16 to keep the fixture small; the reference loads them into float32.
    state = collections.OrderedDict(
        (name, value.half() if value.is_floating_point() else value)
        for name, value in net.state_dict().items())
    torch.save({"epoch": 0, "model_state_dict": state}, weights)

    detector = detector_class(n_channels=3, layer_size=args.width, window_height=16,
                              window_width=16, image_height=height, image_width=image_width,
                              checkpoint_path=weights, cuda=False)
    # The reference runs in float64, so that the fixture holds its answer without float32's
    # rounding: in float32 its own descriptors differ from float64's by up to 1.7e-4 on these
    # images (keypoints by 4e-4 px, which the descriptors inherit through their gradient), more
    # than the tolerance the parity test holds the C++ extractor to.
    detector.net.double()
    detector.keypoint_block.double()
    outputs = {}
    for side, image in images.items():
        tensor = torch.from_numpy(image).permute(2, 0, 1).unsqueeze(0).double() / 255.0
        with torch.no_grad():
            keypoints, descriptors, scores = detector.run(tensor)
        outputs[side + "_image"] = torch.from_numpy(image.copy())
        outputs[side + "_keypoints"] = keypoints[0].contiguous()
        outputs[side + "_descriptors"] = descriptors[0].contiguous()
        outputs[side + "_scores"] = scores[0, 0].contiguous()
    torch.save(outputs, os.path.join(args.out, "outputs.pth"))
    for name, tensor in outputs.items():
        print(name, tuple(tensor.shape), tensor.dtype)


if __name__ == "__main__":
    main()
