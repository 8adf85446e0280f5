"""The paper's Fig. 5, Fig. 6 and Table I from its own robot's data (predicted only, no
simulation), then executed on the simulator for one kind.

    MUJOCO_GL=egl .venv/bin/python examples/reproduce_paper.py
"""

from likeme.experiments import reproduce

paper = reproduce(out="paper-report", model="gambit", executions=0)
print(paper.predicted["pear"])            # the paper's Table I rows for the pear

sim = reproduce(out="sim-report", kinds=["lemon"], trials=5, executions=3, workers=2,
                progress=True)
print(sim.executed.rates["lemon"])        # what the simulated robot actually achieved
print("open", sim.files["report.html"])
