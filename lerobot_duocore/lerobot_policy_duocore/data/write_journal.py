"""A journal that makes appending one episode to a LeRobotDataset all-or-nothing across crashes.

LeRobot rewrites `meta/info.json` (the episode count) in `save_episode`, before `finalize` closes the
parquet files that hold the episode's data and metadata: a crash in between leaves a dataset that
claims an episode its files do not hold, and that no longer loads. Around each write the journal
keeps copies of the metadata files LeRobot rewrites and the list of files that existed; `recover`
restores that state (the interrupted episode is lost, every earlier one kept). An episode written
after `LeRobotDataset.resume` only adds new files, so removing the new ones is a complete undo.
"""

from __future__ import annotations

import json
import os
import shutil
from pathlib import Path

#: The journal file: present while a write is in progress.
JOURNAL = ".episode_write.json"
#: Copies of the rewritten metadata files.
BACKUP = ".episode_write_backup"
#: Metadata files an episode write may rewrite in place.
REWRITTEN = ("meta/info.json", "meta/stats.json", "meta/tasks.parquet")


def _entries(root: Path, directories: bool = False) -> set[str]:
    """Files (or folders) below root, relative, without the journal's own."""
    skip = (JOURNAL, JOURNAL + ".tmp", BACKUP)
    return {str(p.relative_to(root)) for p in root.rglob("*")
            if p.is_dir() == directories and p.relative_to(root).parts[0] not in skip}


def begin(root: str | Path) -> None:
    """Record the dataset's state before an episode write."""
    root = Path(root)
    backup = root / BACKUP
    shutil.rmtree(backup, ignore_errors=True)
    for name in REWRITTEN:
        if (root / name).is_file():
            (backup / name).parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(root / name, backup / name)
    temporary = root / (JOURNAL + ".tmp")
    temporary.write_text(json.dumps({"files": sorted(_entries(root)), "folders": sorted(_entries(root, True))}))
    os.replace(temporary, root / JOURNAL)  # atomic: from here on, the write can be undone


def commit(root: str | Path) -> None:
    """The write is complete: forget the journal."""
    root = Path(root)
    os.remove(root / JOURNAL)  # atomic commit point
    shutil.rmtree(root / BACKUP, ignore_errors=True)


def recover(root: str | Path) -> bool:
    """Undo a write a crash interrupted (restore the metadata, delete the new files); True if one was."""
    root = Path(root)
    journal = root / JOURNAL
    if not journal.is_file():
        return False
    state = json.loads(journal.read_text())
    backup = root / BACKUP
    for name in REWRITTEN:
        if (backup / name).is_file():
            shutil.copy2(backup / name, root / name)
    for name in _entries(root) - set(state["files"]):
        (root / name).unlink()
    for name in sorted(_entries(root, True) - set(state["folders"]), key=len, reverse=True):
        shutil.rmtree(root / name, ignore_errors=True)
    shutil.rmtree(backup, ignore_errors=True)
    journal.unlink()
    return True
