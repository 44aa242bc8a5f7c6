"""The Astribot Suite tasks (installed as `astribot_gym.tasks`).

`TASKS` maps each task's name to the module defining its `TASK` spec; `astribot_gym` registers
`Astribot/<name>-v0` for each without importing them. Adding a task = a module (scene, spec, expert)
plus one line here.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from astribot_gym.tasks.spec import TaskSpec

TASKS: dict[str, str] = {
    "DeliverDrink": "astribot_gym.tasks.deliver_drink",
    "OrganizeShoes": "astribot_gym.tasks.organize_shoes",
    "PickUpToys": "astribot_gym.tasks.pick_up_toys",
    "StoreCatFood": "astribot_gym.tasks.store_cat_food",
    "ThrowToy": "astribot_gym.tasks.throw_toy",
    "ThrowTrash": "astribot_gym.tasks.throw_trash",
}


def get_task(name: str) -> "TaskSpec":
    """The spec of task `name` (e.g. "StoreCatFood")."""
    if name not in TASKS:
        raise ValueError(f"unknown task {name!r}; the suite has {sorted(TASKS)}")
    return importlib.import_module(TASKS[name]).TASK
