"""``likeme demo``: the whole story on the simulated tabletop — explore, learn, show the model,
watch and imitate a few demonstrations, reproduce the paper's figures and table."""

from __future__ import annotations

import argparse
import time
from pathlib import Path
from typing import TYPE_CHECKING, Any

from likeme.commands.explore import add_executor_arguments
from likeme.commands.robot_options import add_robot_options, robot_factory
from likeme.commands.show import model_tables

if TYPE_CHECKING:
    from likeme.core import Model
    from likeme.loops.imitate import Episode
    from likeme.robot import Robot

HELP = "the whole story on the simulator: explore, learn, watch, imitate, reproduce"

#: How many demonstrations are shown one by one.
N_EPISODES = 5
#: From this one on, the robot's own object starts elsewhere than the human's.
ELSEWHERE_FROM = 3


def episodes(domain: Any, n: int = N_EPISODES) -> list[tuple]:
    """The demonstrations shown one by one: (kind, motion, from, to, robot's object from),
    taking the domain's kinds, motions and interesting demonstrations in turn."""
    from likeme.core import demonstrations

    demos, kinds, motions = demonstrations(domain), domain.kinds, domain.motions
    out = []
    for j in range(n):
        initial, final = demos[j % len(demos)]
        robot_from = None
        if j >= ELSEWHERE_FROM:
            others = [s for s in domain.states if s not in (initial, final)] or [initial]
            robot_from = others[j % len(others)]
        out.append((kinds[j % len(kinds)], motions[j % len(motions)], initial, final,
                    robot_from))
    return out


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--out", default="likeme-report",
                        help="folder for the log, model, figures and report")
    parser.add_argument("--trials", type=int, default=10,
                        help="exploration trials per kind, state and action (default 10)")
    parser.add_argument("--executions", type=int, default=10,
                        help="executions per demonstration and approach (default 10)")
    parser.add_argument("--tau", type=float, default=0.5, help="act-or-ask threshold")
    parser.add_argument("--seed", type=int, default=0, help="base seed (default 0)")
    add_executor_arguments(parser)
    add_robot_options(parser)


def _imitate_task(robot: Robot, model: Model, episode: tuple[str, str, str, str, str | None],
                  tau: float, seed: int) -> Episode:
    from likeme.core import Costs
    from likeme.loops.imitate import Demonstration, ImitateSettings, imitate

    kind, motion, initial, final, robot_from = episode
    shown = Demonstration(kind=kind, initial=initial, final=final, motion=motion,
                          robot_from=robot_from)
    return imitate(model, robot, demonstration=shown,
                   settings=ImitateSettings(costs=Costs.from_tau(tau)), seed=seed)


def resume_hint(args: argparse.Namespace) -> str:
    """What an interrupted demo kept (the CLI prints it on Ctrl-C)."""
    return f"{args.out} keeps every finished trial and run"


def run(args: argparse.Namespace) -> int:
    from likeme.base.files import make_folder
    from likeme.commands.explore import check_executor_flags
    from likeme.commands.explore import summary as explore_summary
    from likeme.commands.imitate import story
    from likeme.commands.reproduce import check
    from likeme.core import check_mimic, learn
    from likeme.experiments import reproduce
    from likeme.experiments.provenance import ran_on
    from likeme.experiments.settings import ReproduceSettings
    from likeme.loops.explore import ExploreSettings, explore, make_executor

    tau = check(args)
    executor = check_executor_flags(args)
    factory = robot_factory(args)
    spec = factory.spec()
    check_mimic(spec.domain, where=spec.source)   # before any robot work
    ran = ran_on(robot=factory, domain=spec.domain, spec=spec)
    on = ("on the simulated tabletop" if ran.simulated and ran.is_paper
          else f"{ran.where} ({ran.domain})")
    shown = episodes(spec.domain)
    start = time.perf_counter()
    out = make_folder(Path(args.out))
    log = out / "explore.jsonl"
    print(f"likeme demo: goal-based imitation {on}; everything goes into {out}/",
          flush=True)
    with make_executor(factory, executor) as pool:
        print(f"\n[1/4] self-discovery: the robot tries each action {args.trials} times per "
              f"kind and table state, and watches what happens -> {log}", flush=True)
        explored = explore(factory, settings=ExploreSettings(
            log=log, trials=args.trials, seed=args.seed, progress=True), domain=spec, pool=pool)
        print("\n".join(explore_summary(explored)))
        model = learn(log)
        model.save(out / "model.json")
        print(f"\n[2/4] learned model P(X_f | X_i, A) -> {out / 'model.json'}")
        print("\n\n".join(model_tables(model, explored_starts_only=True)), flush=True)
        print(f"\n[3/4] watching the human and imitating ({len(shown)} demonstrations)",
              flush=True)
        jobs = [(model, ep, tau, args.seed) for ep in shown]
        done = dict(pool.run(_imitate_task, jobs))
        for i in range(len(shown)):
            print(f"  demonstration {i + 1}:")
            print("\n".join("    " + line for line in story(done[i])))
        print(f"\n[4/4] reproducing the paper: Fig. 5, Fig. 6, Table I predicted and executed "
              f"({args.executions} runs per demonstration and approach)", flush=True)
        result = reproduce(out=out, robot=factory, domain=spec, pool=pool,  # reuses the log
                           settings=ReproduceSettings(trials=args.trials,
                                                      executions=args.executions, tau=tau,
                                                      seed=args.seed, progress=True))
    print((out / "table1.md").read_text().rstrip())
    print(f"\ndone in {time.perf_counter() - start:.0f} s. Open {out / 'report.html'} "
          f"(figures {out / 'fig5.png'}, {out / 'fig6.png'}; table {out / 'table1.md'}; "
          f"log {log}; model {out / 'model.json'}).")
    if result.executed is not None and result.executed.disagreements:
        print(f"note: perception disagreed with ground truth on "
              f"{result.executed.disagreements} executed runs (see the report)")
    return 0
