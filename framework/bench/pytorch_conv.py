#!/usr/bin/python3
"""PyTorch's Conv2d at the shapes of bench_autodiff's conv_* keys: the HO2 paper's
pixel torso (appendix B.2: three conv layers of [128, 64, 64] channels, kernels 4, 3,
3, stride 2, no padding, elu) on a batch of 256 64x64x3 images, forward alone
(no_grad) and forward + backward of sum(out * W): gradients of filters and biases,
none for the images (constants in bench_autodiff too). Prints
`torch_conv_images_per_s_forward_t<T>` and `torch_conv_images_per_s_train_t<T>`
for T in the threads given (default 1 2), each from the mean time of at least 3
calls and 3 s after one warm-up call, as bench_autodiff's time_per_call.

usage: framework/bench/pytorch_conv.py [THREADS...]
"""
import sys
import time

import torch


def torso():
    return torch.nn.Sequential(
        torch.nn.Conv2d(3, 128, 4, stride=2), torch.nn.ELU(),
        torch.nn.Conv2d(128, 64, 3, stride=2), torch.nn.ELU(),
        torch.nn.Conv2d(64, 64, 3, stride=2), torch.nn.ELU())


def seconds_per_call(call):
    call()  # warm-up: buffers reach their size
    calls, start = 0, time.perf_counter()
    while calls < 3 or time.perf_counter() - start < 3.0:
        call()
        calls += 1
    return (time.perf_counter() - start) / calls


def main():
    threads = [int(t) for t in sys.argv[1:]] or [1, 2]
    torch.manual_seed(2)
    batch = 256
    net = torso()
    images = torch.rand(batch, 3, 64, 64)
    out_weights = torch.rand(batch, 64, 7, 7)

    def forward():
        with torch.no_grad():
            net(images)

    def train():
        net.zero_grad(set_to_none=False)
        (net(images) * out_weights).sum().backward()

    for t in threads:
        torch.set_num_threads(t)
        print(f"torch_conv_images_per_s_forward_t{t} {batch / seconds_per_call(forward):.1f}", flush=True)
        print(f"torch_conv_images_per_s_train_t{t} {batch / seconds_per_call(train):.1f}", flush=True)


if __name__ == "__main__":
    main()
