#!/usr/bin/env python3
"""The PyTorch reference of BM_DdqnUpdateCompactBatch64 (bench/nn_bench.cpp): the same double-DQN
update of the same networks, built from the same model cards, on one thread.

One update: fresh NoisyNet noise for the online and target networks, online and target forwards on
s' (double-DQN targets, eq. 9), the online forward and backward on s (loss eq. 10 with PER weights),
the RND target forward and the predictor forward and backward on the depth stack of s' (eq. 6),
one Adam step over the online network and the predictor. Writes Google Benchmark JSON (median,
mean, stddev of per-repetition times) under the name BM_TorchDdqnUpdateCompactBatch64.
"""
import argparse
import json
import math
import os
import statistics
import sys
import time

import torch
import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def noise_shape(x):
    return x.sign() * x.abs().sqrt()


class NoisyLinear(torch.nn.Module):
    """Factorised Gaussian NoisyNet layer (eq. 4-5), the noise fixed between resample() calls."""

    def __init__(self, inputs, outputs, sigma0):
        super().__init__()
        bound = 1.0 / math.sqrt(inputs)
        self.weight_mu = torch.nn.Parameter(torch.empty(outputs, inputs).uniform_(-bound, bound))
        self.bias_mu = torch.nn.Parameter(torch.empty(outputs).uniform_(-bound, bound))
        self.weight_sigma = torch.nn.Parameter(torch.full((outputs, inputs), sigma0 * bound))
        self.bias_sigma = torch.nn.Parameter(torch.full((outputs,), sigma0 * bound))
        self.register_buffer("noise_in", torch.zeros(inputs))
        self.register_buffer("noise_out", torch.zeros(outputs))

    def resample(self):
        self.noise_in.copy_(noise_shape(torch.randn_like(self.noise_in)))
        self.noise_out.copy_(noise_shape(torch.randn_like(self.noise_out)))

    def forward(self, x):
        weight = self.weight_mu + self.weight_sigma * torch.outer(self.noise_out, self.noise_in)
        bias = self.bias_mu + self.bias_sigma * self.noise_out
        return torch.nn.functional.linear(x, weight, bias)


def stack(specs, shape, sigma0):
    layers = []
    for spec in specs:
        kind = spec["type"]
        if kind == "relu":
            layers.append(torch.nn.ReLU())
            continue
        if kind == "conv2d":
            kh, kw = spec["kernel"]
            sh, sw = spec["stride"]
            ph, pw = spec.get("padding", [0, 0])
            layers.append(torch.nn.Conv2d(shape[0], spec["out"], (kh, kw), (sh, sw), (ph, pw)))
            shape = [spec["out"], (shape[1] + 2 * ph - kh) // sh + 1, (shape[2] + 2 * pw - kw) // sw + 1]
            continue
        inputs = math.prod(shape)
        if len(shape) > 1:
            layers.append(torch.nn.Flatten())
        layers.append(torch.nn.Linear(inputs, spec["out"]) if kind == "linear"
                      else NoisyLinear(inputs, spec["out"], sigma0))
        shape = [spec["out"]]
    return torch.nn.Sequential(*layers), shape


class DualBranch(torch.nn.Module):
    def __init__(self, card):
        super().__init__()
        sigma0 = card["noisy_sigma0"]
        self.depth, d = stack(card["branches"]["depth"], card["inputs"]["depth"]["shape"], sigma0)
        self.map, m = stack(card["branches"]["map"], card["inputs"]["map"]["shape"], sigma0)
        joint = [d[0] + m[0]]
        self.value, _ = stack(card["streams"]["value"], joint, sigma0)
        self.a1, _ = stack(card["streams"]["linear_advantage"], joint, sigma0)
        self.a2, _ = stack(card["streams"]["angular_advantage"], joint, sigma0)

    def resample(self):
        for module in self.modules():
            if isinstance(module, NoisyLinear):
                module.resample()

    def forward(self, depth, map_):
        f = torch.cat([self.depth(depth), self.map(map_)], dim=1)
        v = self.value(f)
        a1 = self.a1(f)
        a2 = self.a2(f)
        return v + a1 - a1.mean(dim=1, keepdim=True), v + a2 - a2.mean(dim=1, keepdim=True)


def load(name):
    with open(os.path.join(ROOT, "models", name + ".yaml")) as handle:
        return yaml.safe_load(handle)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--card", default="compact")
    parser.add_argument("--batch", type=int, default=64)
    parser.add_argument("--repetitions", type=int, default=15)
    parser.add_argument("--min-time", type=float, default=0.5, help="seconds per repetition")
    parser.add_argument("--out", required=True)
    args = parser.parse_args()
    torch.set_num_threads(1)
    torch.manual_seed(1)
    card = load(args.card)
    online = DualBranch(card)
    target = DualBranch(card)
    target.load_state_dict(online.state_dict())
    rnd_card = load("rnd")
    rnd_target, _ = stack(rnd_card["branches"]["depth"], rnd_card["inputs"]["depth"]["shape"], 0.0)
    rnd_predictor, _ = stack(rnd_card["branches"]["depth"], rnd_card["inputs"]["depth"]["shape"], 0.0)
    for p in rnd_target.parameters():
        p.requires_grad_(False)
    optimiser = torch.optim.Adam(list(online.parameters()) + list(rnd_predictor.parameters()),
                                 lr=1e-4, betas=(0.9, 0.999), eps=1e-8)
    n = args.batch
    dshape = card["inputs"]["depth"]["shape"]
    mshape = card["inputs"]["map"]["shape"]
    s_depth, s_map = torch.rand(n, *dshape), torch.rand(n, *mshape)
    n_depth, n_map = torch.rand(n, *dshape), torch.rand(n, *mshape)
    a1 = torch.randint(0, 9, (n,))
    a2 = torch.randint(0, 9, (n,))
    reward = torch.rand(n) - 0.5
    done = (torch.rand(n) < 0.02).float()
    weight = 0.5 + 0.5 * torch.rand(n)

    def update():
        online.resample()
        target.resample()
        with torch.no_grad():
            q1n, q2n = online(n_depth, n_map)
            t1, t2 = target(n_depth, n_map)
            keep = 0.99 * (1.0 - done)
            y1 = reward + keep * t1.gather(1, q1n.argmax(1, keepdim=True)).squeeze(1)
            y2 = reward + keep * t2.gather(1, q2n.argmax(1, keepdim=True)).squeeze(1)
            fixed = rnd_target(n_depth)
        q1, q2 = online(s_depth, s_map)
        q1 = q1.gather(1, a1.unsqueeze(1)).squeeze(1)
        q2 = q2.gather(1, a2.unsqueeze(1)).squeeze(1)
        loss = (weight * (0.4 * (y1 - q1) ** 2 + 0.4 * (y2 - q2) ** 2 + 0.2 * (q1 - q2) ** 2)).mean()
        rnd_loss = ((rnd_predictor(n_depth) - fixed) ** 2).mean()
        optimiser.zero_grad(set_to_none=False)
        (loss + rnd_loss).backward()
        optimiser.step()

    update()  # first-call setup
    times = []
    cpu_times = []
    for _ in range(args.repetitions):
        count = 0
        start = time.perf_counter()
        cpu_start = time.process_time()
        while True:
            update()
            count += 1
            elapsed = time.perf_counter() - start
            if elapsed >= args.min_time:
                break
        times.append(1e3 * elapsed / count)
        cpu_times.append(1e3 * (time.process_time() - cpu_start) / count)
        iterations = count
    name = "BM_TorchDdqnUpdate%sBatch%d" % (args.card.capitalize(), n)
    rows = []
    spread = (lambda v: statistics.stdev(v) if len(v) > 1 else 0.0)
    for aggregate, real, cpu in (
            ("mean", statistics.mean(times), statistics.mean(cpu_times)),
            ("median", statistics.median(times), statistics.median(cpu_times)),
            ("stddev", spread(times), spread(cpu_times))):
        rows.append({"name": "%s_%s" % (name, aggregate), "run_name": name, "run_type": "aggregate",
                     "aggregate_name": aggregate, "repetitions": len(times), "iterations": iterations,
                     "real_time": real, "cpu_time": cpu, "time_unit": "ms",
                     "label": "torch %s, %d thread" % (torch.__version__, torch.get_num_threads())})
    report = {"context": {"date": time.strftime("%Y-%m-%dT%H:%M:%S"), "executable": sys.argv[0],
                          "num_cpus": os.cpu_count(), "library_build_type": "release",
                          "torch": torch.__version__, "threads": torch.get_num_threads()},
              "benchmarks": rows}
    with open(args.out, "w") as handle:
        json.dump(report, handle, indent=2)
    print("%s: median %.2f ms (CPU %.2f ms) over %d repetitions"
          % (name, statistics.median(times), statistics.median(cpu_times), len(times)))


if __name__ == "__main__":
    main()
