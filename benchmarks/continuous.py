"""Continuous self-model timings: fitting on 1,000 trials, one goal inference + action
choice, and this package's numpy GP prediction against scikit-learn's (the named peer:
the same fitted hyperparameters, answers checked equal first), same process.

The log comes from the ScriptedRobot on the shipped continuous domain (3 kinds x 2 start
states x 2 parameterised actions x 84 trials = 1,008 trials), explored once into --log.
Times are CPU seconds (``time.process_time``) per call, so other processes on a shared
machine count only through the caches they share; BLAS runs single-threaded.

    OMP_NUM_THREADS=1 .venv/bin/python benchmarks/continuous.py [--quick] [--log FILE]
"""

from __future__ import annotations

import argparse
import time
import warnings
from importlib import resources
from pathlib import Path

import numpy as np

from likeme.continuous import decide_place, learn_continuous
from likeme.continuous.gp import _basis, _sklearn
from likeme.loops.param_trials import explore_continuous
from likeme.spec import load_domain
from likeme.testing import ScriptedRobot

TRIALS = 84      # per (kind, start state, action): 1,008 trials in all
DEMOS = 12       # goal inferences timed [count]


def cpu(fn, repeat: int) -> float:
    """Median CPU time of one call [s] over ``repeat`` calls."""
    times = []
    for _ in range(repeat):
        t = time.process_time()
        fn()
        times.append(time.process_time() - t)
    return float(np.median(times))


def main() -> None:
    ap = argparse.ArgumentParser(allow_abbrev=False)
    ap.add_argument("--quick", action="store_true", help="a 10th of the trials, 3 demos")
    ap.add_argument("--log", default="/tmp/likeme-bench-continuous.jsonl")
    args = ap.parse_args()
    spec = load_domain(Path(str(resources.files("likeme").joinpath(
        "data/domains/continuous.toml"))))
    trials = TRIALS // 10 if args.quick else TRIALS
    explore_continuous(ScriptedRobot(domain=spec), log=args.log, trials=trials, seed=0)
    n = sum(1 for _ in open(args.log)) - 1
    fit = cpu(lambda: learn_continuous(args.log, spec), 1 if args.quick else 3)
    model = learn_continuous(args.log, spec)
    print(f"fit on {n} trials ({len(model.actions_)} kind x action models): {fit:.2f} s CPU "
          f"(target < 2 s)")
    rng = np.random.default_rng(1)
    demos = []
    for _ in range(3 if args.quick else DEMOS):
        kind = spec.domain.kinds[int(rng.integers(3))]
        start = spec.regions["left"].sample(rng) if rng.random() < 0.5 else \
            spec.regions["right"].sample(rng)
        demos.append((kind, np.asarray(start), np.asarray(spec.regions["right"].sample(rng))))
    decide_place(model, kind=demos[0][0], start=demos[0][1], end=demos[0][2])   # warm caches
    times = [cpu(lambda d=d: decide_place(model, kind=d[0], start=d[1], end=d[2]), 1)
             for d in demos]
    print(f"one goal inference + action choice: median {np.median(times) * 1000:.0f} ms, "
          f"max {np.max(times) * 1000:.0f} ms CPU over {len(demos)} demonstrations "
          "(target < 50 ms)")
    own = [np.asarray(spec.regions["left"].sample(rng)) for _ in demos]
    times = [cpu(lambda d=d, o=o: decide_place(model, kind=d[0], start=d[1], end=d[2],
                                               robot_start=o), 1)
             for d, o in zip(demos, own, strict=True)]
    print(f"the same with the robot's object elsewhere (no shared coarse pass): median "
          f"{np.median(times) * 1000:.0f} ms, max {np.max(times) * 1000:.0f} ms CPU")
    m = model.actions_[("lemon", "place_at")]
    gp = m.gps_["completed"]
    reg = _sklearn(gp.x_.shape[1], fit=False)
    reg.set_params(kernel=reg.kernel.clone_with_theta(np.log([gp.signal_, *gp.lengths_,
                                                              gp.noise_])))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        reg.fit(gp.x_, gp.y_ - _basis(gp.x_) @ gp.beta_)
    z = np.random.default_rng(2).random((1024, gp.x_.shape[1]))
    ref_mean, ref_std = reg.predict(z, return_std=True)
    mean, var = gp.predict(z)
    assert np.allclose(mean, ref_mean + _basis(z) @ gp.beta_, atol=1e-8)
    assert np.allclose(np.sqrt(var), ref_std, rtol=1e-6, atol=1e-9)
    mine = cpu(lambda: gp.predict(z), 20)
    peer = cpu(lambda: reg.predict(z, return_std=True), 20)
    print(f"GP prediction at 1,024 points on {len(gp.x_)} trials: likeme {mine * 1000:.2f} ms, "
          f"scikit-learn {peer * 1000:.2f} ms (ratio {peer / mine:.1f}x)")


if __name__ == "__main__":
    main()
