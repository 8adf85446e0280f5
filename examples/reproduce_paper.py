"""The paper's Fig. 5, Fig. 6 and Table I from its own robot's data (predicted only, no
simulation), then executed on the simulator for one kind.

    MUJOCO_GL=egl .venv/bin/python examples/reproduce_paper.py [--trials 5] [--executions 3]
    .venv/bin/python examples/reproduce_paper.py --robot scripted    # MuJoCo-free, seconds

Worker processes are started with 'spawn', which re-imports this script in each of them:
keep the work under ``if __name__ == "__main__":``.
"""

import argparse

from likeme.experiments import ReproduceSettings, reproduce
from likeme.loops.explore import ExecutorSettings
from likeme.testing import ScriptedRobot


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__, allow_abbrev=False,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--trials", type=int, default=5, help="exploration trials per state and action")
    p.add_argument("--executions", type=int, default=3, help="runs per demonstration and approach")
    p.add_argument("--workers", type=int, default=2, help="simulators running in parallel")
    p.add_argument("--robot", choices=("simulator", "scripted"), default="simulator",
                   help="the MuJoCo simulator, or likeme.testing.ScriptedRobot (moves objects "
                        "by the Gambit robot's own counts)")
    args = p.parse_args()
    robot = {"robot": ScriptedRobot} if args.robot == "scripted" else {}

    paper = reproduce(out="paper-report", model="gambit",
                      settings=ReproduceSettings(executions=0))
    print("paper, pear:", paper.predicted["pear"])   # the paper's Table I rows for the pear

    run = ReproduceSettings(kinds=["lemon"], trials=args.trials, executions=args.executions,
                            progress=True)
    sim = reproduce(out="sim-report", settings=run,
                    executor=ExecutorSettings(workers=args.workers), **robot)
    print(f"{args.robot}, lemon:", sim.executed.rates["lemon"])   # what it actually achieved
    print("open", sim.files["report.html"])


if __name__ == "__main__":
    main()
