#!/usr/bin/python3
"""Writes the torch.save fixtures of tests/localization/torch_pickle_test.cc.

Run with Debian's Python, which has python3-torch 1.13 (the pyenv python3 on PATH has no torch):

    /usr/bin/python3 tools/make_torch_pickle_fixtures.py

It writes, into tests/data/torch_pickle/ (a few KB each, fixed seeds, the same bytes on every run):
  state_dict.pth        a bare state dict (torch.save(model.state_dict())) of Conv2d + BatchNorm2d,
                        plus a float16 tensor, a float64 and an int64 tensor, a parameter that is a
                        transposed view of another tensor (non-contiguous, saved as is) and slices
                        that share storage with another tensor (torch.save keeps the one storage
                        and records each view's offset and strides).
  checkpoint.pth        a training checkpoint as the paper's code writes it
                        (src/utils/early_stopping.py): epoch, model_state_dict, the optimizer state
                        of Adam after one step, the loss as numpy.float64 and train/valid statistics
                        as instances of a Python class src.utils.statistics.Statistics holding
                        numpy arrays, lists and dicts.
  checkpoint_protocol5.pth
                        the same checkpoint at pickle protocol 5 (pickle_protocol=5): the opcodes
                        of protocols 3 to 5 (FRAME, STACK_GLOBAL, MEMOIZE, BYTEARRAY8, ...).
  legacy.pth            a dict in the pre-1.6 format (_use_new_zipfile_serialization=False), without
                        tensors: that format names storages by memory address, so a file with
                        tensors would differ on each run.
  not_a_state_dict.pth  a list of ints.
  bad_pickle.pth        a torch zip archive whose data.pkl holds an unknown opcode.
  expected.txt          per tensor of state_dict.pth and of the checkpoints' model_state_dict, a
                        line `file name dtype shape sum first_value`: shape as [d0,d1,...], the sum
                        of the values in float64 and the first value (row-major) written with repr
                        (17 significant digits).
"""

import pathlib
import sys
import types

import numpy as np
import torch
from torch import nn

OUT = pathlib.Path(__file__).resolve().parent.parent / "tests" / "data" / "torch_pickle"


class Statistics:
    """Stands in for the paper's src.utils.statistics.Statistics: the same attributes."""

    def __init__(self, rng):
        self.epoch_losses = {"total": [0.5, 0.25], "pose": [0.125]}
        self.epoch_errors = rng.standard_normal((2, 6))
        self.outputs_se3 = {"run_1": [np.eye(4)]}
        self.targets_se3 = {"run_1": [np.eye(4)]}
        self.outputs_log = {"run_1": np.zeros((1, 6))}
        self.targets_log = {"run_1": np.zeros((1, 6))}
        self.live_run_ids = ["run_1"]
        self.map_run_id = 0
        self.sample_ids = {"run_1": ["run_1-0-1-2"]}


def register_statistics_module():
    """Pickle stores classes by module and name and checks that they import: make
    src.utils.statistics importable so that the checkpoint names the paper's class."""
    for name in ("src", "src.utils", "src.utils.statistics"):
        sys.modules.setdefault(name, types.ModuleType(name))
    Statistics.__module__ = "src.utils.statistics"
    sys.modules["src.utils.statistics"].Statistics = Statistics


def small_model():
    model = nn.Sequential(nn.Conv2d(3, 4, 3), nn.BatchNorm2d(4))
    # Running statistics other than their initial zeros and ones.
    model(torch.randn(2, 3, 5, 5))
    return model


def state_dict_fixture():
    torch.manual_seed(0)
    state = small_model().state_dict()
    state["half"] = torch.randn(2, 3).half()
    state["double"] = torch.randn(3, dtype=torch.float64)
    state["long"] = torch.arange(-2, 4, dtype=torch.int64).reshape(2, 3)
    # A parameter that is a transposed view of another tensor: one storage, strides (1, 4).
    original = torch.randn(3, 4)
    state["original"] = original
    state["transposed"] = nn.Parameter(original.t())
    # Views into one storage: saved once, the views with their offsets and strides.
    base = torch.randn(10)
    state["base"] = base
    state["slice"] = base[3:7]
    matrix = torch.randn(4, 5)
    state["matrix"] = matrix
    state["column"] = matrix[:, 2]
    return state


def checkpoint_fixture():
    torch.manual_seed(1)
    rng = np.random.default_rng(1)
    model = small_model()
    optimizer = torch.optim.Adam(model.parameters(), lr=1e-3)
    loss = model(torch.randn(2, 3, 5, 5)).square().mean()
    optimizer.zero_grad()
    loss.backward()
    optimizer.step()
    return {
        "epoch": 3,
        "model_state_dict": model.state_dict(),
        "optimizer_state_dict": optimizer.state_dict(),
        "loss": np.float64(loss.item()),
        "train_stats": Statistics(rng),
        "valid_stats": Statistics(rng),
    }


def bad_pickle_fixture(path):
    """A torch zip archive (torch's own writer) whose data.pkl is a dict cut by opcode 0xff."""
    data = b"\x80\x02}q\x00X\x01\x00\x00\x00a\xff."
    writer = torch._C.PyTorchFileWriter(str(path))
    writer.write_record("data.pkl", data, len(data))
    writer.write_end_of_file()


def expected_lines(file_name, state):
    lines = []
    for name, tensor in state.items():
        dtype = str(tensor.dtype).replace("torch.", "")
        shape = "[" + ",".join(str(d) for d in tensor.shape) + "]"
        total = tensor.detach().double().sum().item()
        first = tensor.detach().flatten()[0].item()
        lines.append(f"{file_name} {name} {dtype} {shape} {total!r} {first!r}")
    return lines


def main():
    OUT.mkdir(parents=True, exist_ok=True)
    register_statistics_module()
    state = state_dict_fixture()
    torch.save(state, OUT / "state_dict.pth")
    checkpoint = checkpoint_fixture()
    torch.save(checkpoint, OUT / "checkpoint.pth")
    torch.save(checkpoint, OUT / "checkpoint_protocol5.pth", pickle_protocol=5)
    torch.save({"epoch": 1, "weights": [0.5, 1.5]}, OUT / "legacy.pth",
               _use_new_zipfile_serialization=False)
    torch.save([1, 2, 3], OUT / "not_a_state_dict.pth")
    bad_pickle_fixture(OUT / "bad_pickle.pth")
    lines = expected_lines("state_dict.pth", state)
    lines += expected_lines("checkpoint.pth", checkpoint["model_state_dict"])
    lines += expected_lines("checkpoint_protocol5.pth", checkpoint["model_state_dict"])
    (OUT / "expected.txt").write_text("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
