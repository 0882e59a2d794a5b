"""The one door every command reads and writes files through, so that no output destroys an
input, no reader blocks or allocates without bound, and no failure leaves half a file.

Readers (`unreadable`, `read_bytes`, `read_text`) refuse anything but a regular file below a
size limit, checked with os.stat before the file is opened and again on the open descriptor:
a FIFO, a device, a socket or a directory is never opened blocking.

Writers are planned first: `check_outputs` refuses, before any work, every output that is not
a regular file or absent (a device, a FIFO, a directory, a symlink loop), that is one of the
command's inputs (by path or by inode, so hard links count), that two outputs share, whose
folder is not writable, or whose name (or a name derived from it, such as a partial file) is
longer than the file system allows. Then `write_atomically` writes through a temporary file and
`os.replace`, removing the temporary file when the disk is full, and `LockedFile` holds an
exclusive lock on a file a run appends to, so that a second run is refused instead of mixing
its records into the first's.
"""

from __future__ import annotations

import contextlib
import errno
import fcntl
import os
import stat
from collections.abc import Callable, Iterable, Mapping
from pathlib import Path
from typing import IO

from pegbt.core.diagnostics import Diagnostic, InputError

NOT_FOUND = "file not found"
# What the readers of run outputs accept at most (tree and cell files: yamlnodes.MAX_FILE_BYTES).
# A results file holds about 300 bytes an episode, a trace about 600 kB an episode of physics.
MAX_RESULTS_BYTES = 256 * 2**20
MAX_TRACE_BYTES = 1 * 2**30

_KINDS = (
    (stat.S_ISDIR, "a directory"),
    (stat.S_ISFIFO, "a FIFO"),
    (stat.S_ISSOCK, "a socket"),
    (stat.S_ISCHR, "a character device"),
    (stat.S_ISBLK, "a block device"),
)


def _kind(mode: int) -> str:
    return next((name for test, name in _KINDS if test(mode)), "a special file")


def _why(exc: OSError) -> str:
    if exc.errno == errno.ELOOP:
        return "a symlink loop"
    if exc.errno == errno.ENAMETOOLONG:
        return "the name is longer than the file system allows"
    return exc.strerror or str(exc)


def unreadable(file: Path | str, limit: int) -> str | None:
    """Why `file` may not be read as an input of at most `limit` bytes, or None."""
    try:
        info = os.stat(file)
    except FileNotFoundError:
        return NOT_FOUND
    except OSError as exc:
        return f"cannot read file: {_why(exc)}"
    if not stat.S_ISREG(info.st_mode):
        return f"not a regular file ({_kind(info.st_mode)})"
    if info.st_size > limit:
        return f"file is {info.st_size:,} bytes, more than the limit of {limit:,}"
    return None


def read_bytes(file: Path | str, limit: int, shown: str | None = None, at: tuple[int, int] = (0, 0)) -> bytes:
    """The content of a regular file of at most `limit` bytes; else InputError naming `shown`
    (default: `file` as given) at line and column `at` (a text format's 1:1, else none)."""
    where = str(file) if shown is None else shown

    def refused(message: str) -> InputError:
        return InputError([Diagnostic(where, *at, message)])

    problem = unreadable(file, limit)
    if problem is not None:
        raise refused(problem)
    try:
        # O_NONBLOCK and fstat: a file swapped for a FIFO after os.stat still cannot block
        fd = os.open(file, os.O_RDONLY | os.O_NONBLOCK)
        with open(fd, "rb") as stream:
            if not stat.S_ISREG(os.fstat(fd).st_mode):
                raise refused("not a regular file")
            data = stream.read(limit + 1)  # bounded even if the file grew since os.stat
    except OSError as exc:
        raise refused(f"cannot read file: {_why(exc)}") from None
    if len(data) > limit:
        raise refused(f"file is more than the limit of {limit:,} bytes")
    return data


def read_text(file: Path | str, limit: int, shown: str | None = None, at: tuple[int, int] = (0, 0)) -> str:
    """`read_bytes` decoded as UTF-8."""
    data = read_bytes(file, limit, shown, at)
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        where = str(file) if shown is None else shown
        raise InputError([Diagnostic(where, *at, f"cannot read file: {exc}")]) from None


def _identity(path: Path) -> tuple[int, int] | None:
    """(device, inode) of an existing file: two names of one file share it."""
    try:
        info = os.stat(path)
    except OSError:
        return None
    return info.st_dev, info.st_ino


def _output_problem(path: Path) -> str | None:
    """Why `path` cannot be written as an output, judged without touching it."""
    try:
        info = os.stat(path)  # follows links: a link to a regular file writes that file
    except (FileNotFoundError, NotADirectoryError):  # absent, or under a file: the folder check says
        info = None
    except OSError as exc:
        return _why(exc)
    if info is not None and not stat.S_ISREG(info.st_mode):
        return f"is {_kind(info.st_mode)}, not a regular file"
    if info is not None and LockedFile.busy(path):
        return "another pegbt run is writing it now"
    folder = next((p for p in (path.parent, *path.parent.parents) if p.exists()), None)
    if folder is None or not folder.is_dir():
        return f"cannot write here ({folder} is not a folder)"
    if not os.access(folder, os.W_OK | os.X_OK) or (info is not None and not os.access(path, os.W_OK)):
        return f"cannot write here ({folder} is not writable)"
    try:
        longest = os.pathconf(folder, "PC_NAME_MAX")
    except (OSError, ValueError):
        longest = 255
    # a temporary name beside it is longer still (write_atomically)
    if len(os.fsencode(_temporary(path).name)) > longest:
        return f"the name is longer than the file system allows ({longest} bytes, with pegbt's temporary suffix)"
    return None


def _real(name: str | Path) -> Path:
    """The path a write lands on: links followed where they resolve (check_outputs refuses a
    loop before any write, with strict resolution)."""
    return Path(os.path.realpath(name, strict=False))


def check_outputs(outputs: Mapping[str, str | Path | None], inputs: Iterable[str | Path]) -> None:
    """Refuse, before any work, every output a command could not write or must not overwrite.
    `outputs` maps each option (as the user would read it: "--json", "the .btproj beside -o")
    to its path, None when not given; `inputs` are every file the command reads."""
    problems: list[Diagnostic] = []
    protected_paths = {_real(path) for path in inputs}
    protected_files = {found for found in map(_identity, protected_paths) if found is not None}
    seen: dict[Path, str] = {}
    for option, name in outputs.items():
        if name is None:
            continue
        try:
            path = Path(os.path.realpath(name, strict=True)) if os.path.lexists(name) else _real(name)
        except FileNotFoundError:  # a link to nothing yet: the write creates its target
            path = _real(name)
        except OSError as exc:
            problems.append(Diagnostic(str(name), 0, 0, f"{option}: {_why(exc)}"))
            continue
        problem = _output_problem(path)
        if problem is not None:
            problems.append(Diagnostic(str(name), 0, 0, f"{option}: {problem}"))
        elif path in protected_paths or _identity(path) in protected_files:
            problems.append(
                Diagnostic(str(name), 0, 0, f"{option}: is an input of this command; it would be overwritten")
            )
        elif path in seen:
            problems.append(Diagnostic(str(name), 0, 0, f"{option}: the same file as {seen[path]}"))
        seen[path] = option
    if problems:
        raise InputError(problems)


def _temporary(path: Path) -> Path:
    return path.with_name(f".{path.name}.{os.getpid()}.tmp")


def write_atomically(path: str | Path, data: str | bytes) -> Path:
    """Write `data` through a temporary file beside `path` and `os.replace`: a reader or a crash
    sees the old file or the new one, never half of one, and a full disk leaves no temporary
    file behind. Raises InputError naming `path`."""
    target = _real(path)
    temporary = _temporary(target)
    payload = data.encode("utf-8") if isinstance(data, str) else data
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        with open(temporary, "wb") as file:
            file.write(payload)
            file.flush()
            os.fsync(file.fileno())
        os.replace(temporary, target)
    except OSError as exc:
        raise InputError([Diagnostic(str(path), 0, 0, f"cannot write: {_why(exc)}")]) from None
    finally:  # a full disk, Ctrl-C: no temporary file stays behind (after a replace it is gone)
        with contextlib.suppress(OSError):
            temporary.unlink()
    return Path(path)


def write_with(path: str | Path, save: Callable[[Path], object]) -> Path:
    """Run `save(temporary_path)` (a library's own writer: matplotlib, numpy), then replace
    `path` with what it wrote, as `write_atomically` does."""
    target = _real(path)
    temporary = target.with_name(f".{target.stem}.{os.getpid()}.tmp{target.suffix}")  # writers read the suffix
    try:
        target.parent.mkdir(parents=True, exist_ok=True)
        save(temporary)
        os.replace(temporary, target)
    except OSError as exc:
        raise InputError([Diagnostic(str(path), 0, 0, f"cannot write: {_why(exc)}")]) from None
    finally:
        with contextlib.suppress(OSError):
            temporary.unlink()
    return Path(path)


class LockedFile:
    """A file one run appends to, locked (flock, exclusive) from the moment it exists until the
    run closes it, so that a second run on the same file is refused, never interleaved.

    `create(path, first)` makes it with `first` as its content and refuses one that exists;
    `replace(path, first)` rewrites one this run may take over (a resumed batch), holding the
    lock across the swap; both write through a locked temporary file, so the name never points
    at an unlocked or half-written file."""

    def __init__(self, path: Path, file: IO[bytes]) -> None:
        self.path, self._file = path, file

    @staticmethod
    def busy(path: str | Path) -> bool:
        """Whether another process holds the lock on `path` now."""
        try:
            fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK)
        except OSError:
            return False
        try:
            fcntl.flock(fd, fcntl.LOCK_SH | fcntl.LOCK_NB)
        except OSError:
            return True
        finally:
            os.close(fd)
        return False

    @classmethod
    def _staged(cls, path: Path, first: bytes) -> tuple[Path, IO[bytes]]:
        temporary = _temporary(path)
        file = open(temporary, "wb")  # noqa: SIM115 - handed to the LockedFile, closed by close()
        try:
            fcntl.flock(file.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
            file.write(first)
            file.flush()
            os.fsync(file.fileno())
        except OSError:
            file.close()
            temporary.unlink(missing_ok=True)
            raise
        return temporary, file

    @classmethod
    def create(cls, path: str | Path, first: bytes) -> LockedFile:
        target = _real(path)  # through a link, as check_outputs judged it
        try:
            temporary, file = cls._staged(target, first)
        except OSError as exc:
            raise InputError([Diagnostic(str(path), 0, 0, f"cannot write: {_why(exc)}")]) from None
        try:
            os.link(temporary, target)  # fails if the name exists: no run takes over another's file
        except OSError as exc:
            file.close()
            if exc.errno == errno.EEXIST:
                message = "another pegbt run is writing it now" if cls.busy(target) else "exists already"
            else:
                message = f"cannot write: {_why(exc)}"
            raise InputError([Diagnostic(str(path), 0, 0, message)]) from None
        finally:
            temporary.unlink(missing_ok=True)
        return cls(target, file)

    @classmethod
    def replace(cls, path: str | Path, first: bytes) -> LockedFile:
        target = _real(path)  # through a link, as check_outputs judged it
        busy = InputError([Diagnostic(str(path), 0, 0, "another pegbt run is writing it now")])
        try:
            old = open(target, "rb")  # noqa: SIM115 - closed below, once the swap is done
        except FileNotFoundError:
            return cls.create(path, first)
        except OSError as exc:
            raise InputError([Diagnostic(str(path), 0, 0, f"cannot open: {_why(exc)}")]) from None
        with old:
            try:
                fcntl.flock(old.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
            except OSError:
                raise busy from None
            # another run may have swapped in its own file between our open and our lock
            if _identity(target) != (os.fstat(old.fileno()).st_dev, os.fstat(old.fileno()).st_ino):
                raise busy
            try:
                temporary, file = cls._staged(target, first)
            except OSError as exc:
                raise InputError([Diagnostic(str(path), 0, 0, f"cannot write: {_why(exc)}")]) from None
            try:
                os.replace(temporary, target)
            except OSError as exc:
                file.close()
                temporary.unlink(missing_ok=True)
                raise InputError([Diagnostic(str(path), 0, 0, f"cannot write: {_why(exc)}")]) from None
        return cls(target, file)

    def append(self, data: bytes) -> None:
        """Add `data` and make it durable; a full disk is one InputError naming the file."""
        try:
            self._file.write(data)
            self._file.flush()
            os.fsync(self._file.fileno())
        except OSError as exc:
            raise InputError([Diagnostic(str(self.path), 0, 0, f"cannot write: {_why(exc)}")]) from None

    def close(self) -> None:
        with contextlib.suppress(OSError):
            self._file.close()
