"""The paper's success-rate table (Astribot Suite, Table "Task Success Rates"), as data.

Each task: the demonstrations DuoCore-WB was trained on, the evaluation trials, the end-to-end
successes, and per subtask (in order, with the paper's wording) k successes of the n trials that
reached it. The suite's subtasks map onto these rows in order; each task's `TaskSpec.protocol` comes
from here.
"""

from __future__ import annotations

from dataclasses import dataclass

from astribot_gym.tasks.spec import Protocol


@dataclass(frozen=True)
class PaperSubtask:
    wording: str
    k: int
    n: int
    mobile: bool = False


@dataclass(frozen=True)
class PaperTask:
    wording: str
    demos: int
    trials: int
    overall: int
    subtasks: tuple[PaperSubtask, ...]

    @property
    def protocol(self) -> Protocol:
        """The evaluation protocol: demonstrations trained on, trials evaluated (a task's `TaskSpec`)."""
        return Protocol(demos=self.demos, trials=self.trials)


#: Keyed by the suite's task names.
PAPER_RESULTS: dict[str, PaperTask] = {
    "DeliverDrink": PaperTask("deliver a drink", 110, 15, 13, (
        PaperSubtask("open the door", 14, 15, mobile=True),
        PaperSubtask("enter the room and place the drink on the table", 13, 14, mobile=True),
    )),
    "StoreCatFood": PaperTask("store cat food", 50, 20, 19, (
        PaperSubtask("pick up the cat food and place it into the cabinet", 19, 20),
        PaperSubtask("close the cabinet door", 19, 19),
    )),
    "ThrowTrash": PaperTask("throw away trash", 100, 30, 13, (
        PaperSubtask("press open the trash bin lid", 15, 30, mobile=True),
        PaperSubtask("throw the paper cup into the trash bin", 15, 15),
        PaperSubtask("close the trash bin lid", 13, 15),
    )),
    "OrganizeShoes": PaperTask("organize shoes", 200, 20, 16, (
        PaperSubtask("pick up shoes with both hands", 17, 20, mobile=True),
        PaperSubtask("place the shoes on the shoe rack", 16, 17, mobile=True),
    )),
    "ThrowToy": PaperTask("throw a toy", 74, 20, 20, (
        PaperSubtask("pick up the toy off the ground", 20, 20),
        PaperSubtask("throw the toy far away (>2m)", 20, 20),
    )),
    # The paper's table lists 19/20 and 16/20 in this task's overall column; 16/20 is the end-to-end
    # rate (its last subtask's successes), 19/20 equals its first subtask's.
    "PickUpToys": PaperTask("pick up toys", 200, 20, 16, (
        PaperSubtask("pick up the toy with right hand", 19, 20),
        PaperSubtask("pick up the toy with left hand", 19, 20),
        PaperSubtask("deliver the toy from the left to the right hand", 16, 19),
    )),
}
