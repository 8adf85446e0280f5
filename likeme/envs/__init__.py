"""Gymnasium environments over any likeme Robot. Importing this package registers
``likeme/Tabletop-v0``::

    import gymnasium as gym
    import likeme.envs
    from likeme.spec import load_domain
    env = gym.make("likeme/Tabletop-v0")               # the MuJoCo simulator
    start, goal = load_domain(None).domain.start_states[:2]   # names from the domain
    obs, info = env.reset(seed=0, options={"kind": "pear", "start": start, "goal": goal})
"""

from likeme.base.extras import require

require("gymnasium", extra="gym", what="likeme.envs")

from likeme.envs.tabletop import ENV_ID, TabletopEnv, register  # noqa: E402

register()

__all__ = ["ENV_ID", "TabletopEnv", "register"]
