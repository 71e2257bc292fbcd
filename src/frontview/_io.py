"""Atomic output: write to a temporary name in the same folder, then rename.

Temporary files from :func:`tempfile.mkstemp` are created ``0600``; before the
rename they get the mode an ordinary ``open(path, "w")`` would have given
(``0666`` less the process umask), so outputs are as readable as any other file
the user writes.
"""

from __future__ import annotations

import json
import os
import shutil
import tempfile
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

__all__ = ["atomic_path", "default_mode", "remove_stale_staging", "staged_folder", "write_json",
           "write_text"]

_UMASK_LOCK = threading.Lock()


def default_mode(*, directory: bool = False) -> int:
    """The mode a new file (``0o666``) or folder (``0o777``) gets under the current umask.

    The umask can only be read by setting it; the lock keeps two threads from
    seeing each other's temporary value.
    """
    with _UMASK_LOCK:
        mask = os.umask(0o022)
        os.umask(mask)
    return (0o777 if directory else 0o666) & ~mask


@contextmanager
def atomic_path(path: str | os.PathLike[str]) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; on success rename it to ``path``.

    On an exception the temporary file is removed and ``path`` is untouched.
    The renamed file has the umask's default mode (see the module docstring).
    """
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{target.name}.", suffix=target.suffix, dir=target.parent)
    os.close(fd)
    tmp_path = Path(tmp)
    try:
        yield tmp_path
        if tmp_path.exists():  # a writer may have replaced it; chmod what is there
            os.chmod(tmp_path, default_mode())
        os.replace(tmp_path, target)
    finally:
        if tmp_path.exists():
            tmp_path.unlink()


def write_text(path: str | os.PathLike[str], text: str) -> None:
    """Write ``text`` to ``path`` atomically."""
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")


def write_json(
    path: str | os.PathLike[str], data: Any, *, default: Callable[[Any], Any] | None = None
) -> None:
    """Write ``data`` as indented JSON to ``path`` atomically."""
    write_text(path, json.dumps(data, indent=2, default=default) + "\n")


# --- staged output folders ---------------------------------------------------------------

STAGING_TAG = ".staging."
"""Staging folders are named ``.<out name>.staging.<pid>.<random>`` beside the output."""


def _exchange(a: Path, b: Path) -> bool:
    """Atomically swap two paths (Linux ``renameat2(RENAME_EXCHANGE)``); False if unsupported."""
    try:
        import ctypes

        libc = ctypes.CDLL(None, use_errno=True)
        renameat2 = libc.renameat2
    except (OSError, AttributeError):
        return False
    at_fdcwd, rename_exchange = -100, 2
    if renameat2(at_fdcwd, os.fsencode(a), at_fdcwd, os.fsencode(b), rename_exchange) == 0:
        return True
    err = ctypes.get_errno()
    if err in (22, 38, 95):  # EINVAL, ENOSYS, EOPNOTSUPP: the filesystem cannot swap
        return False
    raise OSError(err, os.strerror(err), str(b))


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def remove_stale_staging(out: str | os.PathLike[str]) -> list[Path]:
    """Remove staging folders of ``out`` left by runs that were killed; returns them.

    A folder whose process (the pid in its name) is still alive is kept: it may
    be a concurrent run. Folders of the older naming (no pid) are removed.
    """
    target = Path(out)
    prefix = f".{target.name}{STAGING_TAG}"
    removed: list[Path] = []
    if not target.parent.is_dir():
        return removed
    for entry in target.parent.iterdir():
        if not entry.name.startswith(prefix) or not entry.is_dir():
            continue
        pid_text = entry.name[len(prefix):].split(".", 1)[0]
        if pid_text.isdigit() and int(pid_text) != os.getpid() and _alive(int(pid_text)):
            continue
        if pid_text.isdigit() and int(pid_text) == os.getpid():
            continue  # this process's own (a nested use): its context removes it
        shutil.rmtree(entry, ignore_errors=True)
        removed.append(entry)
    return removed


@contextmanager
def staged_folder(out: str | os.PathLike[str]) -> Iterator[Path]:
    """Yield a staging folder beside ``out``; on success it becomes ``out`` atomically.

    The new files replace the old ones all at once: the staging folder first gets
    hard links to the files of ``out`` it does not replace, then the two folders
    are swapped with one ``renameat2(RENAME_EXCHANGE)`` (a plain rename when
    ``out`` does not exist yet). A process killed at any moment leaves either
    the old or the new complete folder, and at most a stale staging folder,
    which the next run into ``out`` removes (:func:`remove_stale_staging`).
    Where the filesystem cannot swap folders, files are moved in one by one.
    On an exception (or an interruption) the staging folder is removed and
    ``out`` is untouched.
    """
    target = Path(out)
    target.parent.mkdir(parents=True, exist_ok=True)
    remove_stale_staging(target)
    staging = Path(tempfile.mkdtemp(prefix=f".{target.name}{STAGING_TAG}{os.getpid()}.",
                                    dir=target.parent))
    try:
        yield staging
        os.chmod(staging, default_mode(directory=True))
        if not target.exists():
            os.rename(staging, target)
            return
        for item in target.iterdir():
            if not (staging / item.name).exists():
                if item.is_dir() and not item.is_symlink():
                    shutil.copytree(item, staging / item.name, symlinks=True,
                                    copy_function=_link_or_copy)
                else:
                    _link_or_copy(item, staging / item.name)
        if not _exchange(staging, target):
            for item in sorted(staging.iterdir()):
                os.replace(item, target / item.name)
    finally:
        shutil.rmtree(staging, ignore_errors=True)  # after a swap: the old folder


def _link_or_copy(src: str | os.PathLike[str], dst: str | os.PathLike[str]) -> None:
    try:
        os.link(src, dst, follow_symlinks=False)
    except OSError:
        shutil.copy2(src, dst, follow_symlinks=False)
