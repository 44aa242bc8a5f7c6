"""Policy speed on this machine: DuoCore-WB vs LeRobot's diffusion policy, on the same batch.

Inference: latency of one action chunk for one observation (three 224x224 cameras, the 43-D state),
10 denoising steps (DDIM), batch 1. Training: samples/s of full AdamW steps (forward, backward,
update) at batch 8. Both policies see the same tensors in the same run; runs are interleaved so
machine noise hits both alike. LeRobot diffusion: its default network (ResNet-18 + spatial softmax,
1-D conv U-Net with 512-1024-2048 channels), no pretrained weights, one observation step and a
32-step horizon like ours. DuoCore is measured at the paper size and with the `cpu` preset.

    python benchmarks/policy_speed.py [--repeats 15] [--train-steps 6]
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np
import torch
from lerobot.configs import FeatureType, PolicyFeature
from lerobot.policies.diffusion.configuration_diffusion import DiffusionConfig
from lerobot.policies.diffusion.modeling_diffusion import DiffusionPolicy

from astribot_gym import conventions as cv
from lerobot_policy_duocore.configuration_duocore import DuoCoreConfig
from lerobot_policy_duocore.modeling_duocore import DuoCorePolicy

CHUNK, STEPS, SIZE, TRAIN_BATCH = 32, 10, 224, 8
STATE, ACTION = "observation.state", "action"


def features() -> tuple[dict, dict]:
    inputs = {
        f"observation.images.{c}": PolicyFeature(FeatureType.VISUAL, (3, SIZE, SIZE)) for c in cv.CAMERAS
    }
    inputs[STATE] = PolicyFeature(FeatureType.STATE, (len(cv.STATE_NAMES),))
    return inputs, {ACTION: PolicyFeature(FeatureType.ACTION, (len(cv.EE_ACTION_NAMES),))}


def policies() -> dict[str, torch.nn.Module]:
    def io():
        inputs, outputs = features()
        return {"input_features": inputs, "output_features": outputs, "device": "cpu"}

    return {
        "duocore (paper size)": DuoCorePolicy(DuoCoreConfig(**io(), num_inference_steps=STEPS)),
        # the preset's `ee_abs` targets are chunked from a dataset; the same network trains on the batch's
        "duocore (cpu preset)": DuoCorePolicy(
            DuoCoreConfig(**io(), preset="cpu", action_representation="ee_delta_ego",
                          num_inference_steps=STEPS)
        ),
        "lerobot diffusion": DiffusionPolicy(
            DiffusionConfig(
                **io(),
                n_obs_steps=1,
                horizon=CHUNK,
                n_action_steps=CHUNK,
                drop_n_last_frames=0,
                pretrained_backbone_weights=None,
                noise_scheduler_type="DDIM",
                num_inference_steps=STEPS,
            )
        ),
    }


def batch(size: int, training: bool, diffusion: bool) -> dict[str, torch.Tensor]:
    """The same normalized tensors for every policy (seeded); LeRobot diffusion wants a time axis on the state."""
    g = torch.Generator().manual_seed(0)
    inputs, outputs = features()
    out = {k: torch.randn(size, *f.shape, generator=g) for k, f in inputs.items()}
    if diffusion:
        out[STATE] = out[STATE][:, None]
    if training:
        out[ACTION] = torch.randn(size, CHUNK, outputs[ACTION].shape[0], generator=g)
        out[f"{ACTION}_is_pad"] = torch.zeros(size, CHUNK, dtype=torch.bool)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=15, help="timed chunks per policy")
    parser.add_argument("--train-steps", type=int, default=6, help="timed training steps per policy")
    parser.add_argument("--output", type=Path, default=Path("benchmarks/results/policy_speed.json"))
    args = parser.parse_args()
    torch.manual_seed(0)
    models = policies()
    latency = {name: [] for name in models}
    with torch.inference_mode():
        for name, policy in models.items():  # warm-up
            policy.eval()
            policy.predict_action_chunk(batch(1, False, "diffusion" in name))
        for _ in range(args.repeats):
            for name, policy in models.items():
                b = batch(1, False, "diffusion" in name)
                start = time.perf_counter()
                policy.predict_action_chunk(b)
                latency[name].append(time.perf_counter() - start)
    step_time = {name: [] for name in models}
    optimizers = {name: torch.optim.AdamW(p.parameters(), lr=1e-4) for name, p in models.items()}
    for step in range(args.train_steps + 1):
        for name, policy in models.items():
            policy.train()
            b = batch(TRAIN_BATCH, True, "diffusion" in name)
            start = time.perf_counter()
            loss, _ = policy.forward(b)
            optimizers[name].zero_grad()
            loss.backward()
            optimizers[name].step()
            if step:  # step 0 warms up
                step_time[name].append(time.perf_counter() - start)
    results = {
        name: {
            "parameters_M": round(sum(p.numel() for p in models[name].parameters()) / 1e6, 1),
            "chunk_latency_ms_median": round(1000 * float(np.median(latency[name])), 1),
            "chunk_latency_ms_min": round(1000 * float(np.min(latency[name])), 1),
            "train_step_s_median": round(float(np.median(step_time[name])), 3),
            "train_samples_per_s": round(TRAIN_BATCH / float(np.median(step_time[name])), 1),
        }
        for name in models
    }
    print(
        f"inference: 1 observation (3 x {SIZE}x{SIZE} + state) -> {CHUNK}-step chunk, {STEPS} DDIM steps; "
        f"training: batch {TRAIN_BATCH}; torch threads {torch.get_num_threads()}"
    )
    print(
        f"{'policy':24s} {'params':>8s} {'chunk median':>13s} {'chunk min':>10s} {'train step':>11s} {'samples/s':>10s}"
    )
    for name, r in results.items():
        print(
            f"{name:24s} {r['parameters_M']:7.1f}M {r['chunk_latency_ms_median']:10.1f} ms "
            f"{r['chunk_latency_ms_min']:7.1f} ms {r['train_step_s_median']:9.3f} s {r['train_samples_per_s']:10.1f}"
        )
    paper, baseline = results["duocore (paper size)"], results["lerobot diffusion"]
    print(
        f"goal: duocore paper-size chunk <= 150 ms and faster than lerobot diffusion: "
        f"{paper['chunk_latency_ms_median']:.1f} ms, "
        f"{baseline['chunk_latency_ms_median'] / paper['chunk_latency_ms_median']:.2f}x faster"
    )
    args.output.parent.mkdir(parents=True, exist_ok=True)
    args.output.write_text(
        json.dumps(
            {
                "repeats": args.repeats,
                "train_batch": TRAIN_BATCH,
                "denoising_steps": STEPS,
                "threads": torch.get_num_threads(),
                "policies": results,
            },
            indent=2,
        )
        + "\n"
    )
    print(f"wrote {args.output}")


if __name__ == "__main__":
    main()
