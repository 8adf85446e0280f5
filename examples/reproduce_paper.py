"""The paper's Fig. 5, Fig. 6 and Table I from its own robot's data (predicted only, no
simulation), then executed on the simulator for one kind.

    MUJOCO_GL=egl .venv/bin/python examples/reproduce_paper.py

Worker processes are started with 'spawn', which re-imports this script in each of them:
keep the work under ``if __name__ == "__main__":``.
"""

from likeme.experiments import reproduce


def main() -> None:
    paper = reproduce(out="paper-report", model="gambit", executions=0)
    print("paper, pear:", paper.predicted["pear"])   # the paper's Table I rows for the pear

    sim = reproduce(out="sim-report", kinds=["lemon"], trials=5, executions=3, workers=2,
                    progress=True)
    print("simulator, lemon:", sim.executed.rates["lemon"])   # what it actually achieved
    print("open", sim.files["report.html"])


if __name__ == "__main__":
    main()
