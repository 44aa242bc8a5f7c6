"""The demonstration dataset schema (LeRobotDataset v3 feature spec, as plain dicts).

One dataset holds every action representation: `action` is the default (`ee_delta_ego`, the paper's),
the others are extra columns, so ablations switch by a config flag instead of re-collecting:

| column | dim | content |
|---|---|---|
| `action` | 29 | EE action, `ee_delta_ego` (`conventions.EE_ACTION_NAMES`) |
| `action.ee_delta_base` | 29 | the same step with base-frame deltas |
| `action.ee_abs` | 29 | the same step with absolute base-frame target poses |
| `action.joint` | 25 | joint action: base velocity and the servo targets reached at the end of the step |
| `executed_action` | 29 | the `ee_delta_ego` action executed: the label's, unless the recorder perturbed it (DART) |

The EE action columns are the labels (what the expert commanded, in each representation); `action.joint`
holds the labelled base velocity and the servo targets that were reached (joint space has no expert
label: under the hands' DART perturbation they include it). `astribot-replay` re-executes an episode
from `executed_action`.

Per frame also: `observation.images.<camera>` (video or image), `observation.state` (43,
`conventions.STATE_NAMES`), `observation.environment_state` (the task's object state,
`TaskSpec.environment_state`: object poses in the base frame, mechanism joints), `subtask_index` (the active subtask), `episode_seed` (to rebuild the
initial state for replay), and the task string (the task's instruction).
"""

from __future__ import annotations

from collections.abc import Sequence

from astribot_gym import conventions as cv

#: The executed action's column (`ee_delta_ego`, 29); not an `action*` key, so no policy predicts it.
EXECUTED = "executed_action"

#: Representation -> dataset column.
ACTION_COLUMNS = {
    "ee_delta_ego": "action",
    "ee_delta_base": "action.ee_delta_base",
    "ee_abs": "action.ee_abs",
    "joint": "action.joint",
}


def dataset_features(
    cameras: Sequence[str] = cv.CAMERAS, image_size: tuple[int, int] = (224, 224), use_videos: bool = True,
    environment_state_names: Sequence[str] = (),
) -> dict[str, dict]:
    """The LeRobotDataset `features` argument for demonstrations of the suite (a task's
    `environment_state_names` add `observation.environment_state`)."""
    features: dict[str, dict] = {
        f"observation.images.{camera}": {
            "dtype": "video" if use_videos else "image",
            "shape": (*image_size, 3),
            "names": ["height", "width", "channels"],
        }
        for camera in cameras
    }
    features["observation.state"] = {"dtype": "float32", "shape": (len(cv.STATE_NAMES),), "names": list(cv.STATE_NAMES)}
    if environment_state_names:
        features["observation.environment_state"] = {
            "dtype": "float32", "shape": (len(environment_state_names),), "names": list(environment_state_names)}
    for representation, column in ACTION_COLUMNS.items():
        names = cv.JOINT_ACTION_NAMES if representation == "joint" else cv.EE_ACTION_NAMES
        features[column] = {"dtype": "float32", "shape": (len(names),), "names": list(names)}
    features[EXECUTED] = {"dtype": "float32", "shape": (len(cv.EE_ACTION_NAMES),),
                          "names": list(cv.EE_ACTION_NAMES)}
    features["subtask_index"] = {"dtype": "int64", "shape": (1,), "names": None}
    features["episode_seed"] = {"dtype": "int64", "shape": (1,), "names": None}
    return features
