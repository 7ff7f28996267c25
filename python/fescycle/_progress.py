"""Progress bars of long work (batches, Dask sweeps, optimisation populations), on stderr.

The bars are tqdm's: a rate, an ETA, terminal-width aware redraws at most 10 times a second,
and plain ``\\r`` lines that notebooks show too. ``progress=None`` (every function's default)
shows a bar when the session is interactive (stderr is a terminal, or a Jupyter kernel runs
the code), so logs and batch jobs stay clean; ``True`` always, ``False`` never.
"""

from __future__ import annotations

import os
import sys
from typing import TYPE_CHECKING, Any, Callable, Optional, Union

if TYPE_CHECKING:
    from tqdm import tqdm


def name(p: Union[str, "os.PathLike[str]"]) -> str:
    """A scenario or experiment as a bar names it: ``ch4.5.2``, or a file's name without .toml."""
    base = os.path.basename(os.fspath(p))
    return base[:-5] if base.endswith(".toml") else base


def wanted(progress: Optional[bool]) -> bool:
    """Whether to show a bar: ``progress`` if given, else whether the session is interactive."""
    if progress is not None and not isinstance(progress, bool):
        raise TypeError(f"progress = {progress!r}: give True, False or None (a bar when the session is interactive)")
    if progress is None:
        isatty = getattr(sys.stderr, "isatty", None)
        return bool(isatty and isatty()) or "ipykernel" in sys.modules
    return progress


def bar(progress: Optional[bool], desc: str, unit: str, total: Optional[int] = None, initial: int = 0) -> Optional[tqdm]:
    """A bar on stderr, or None when ``progress`` says no (see :func:`wanted`)."""
    if not wanted(progress):
        return None
    from tqdm import tqdm

    return tqdm(total=total, initial=initial, desc=desc, unit=unit, file=sys.stderr, dynamic_ncols=True, mininterval=0.1)


def reporter(b: Optional[tqdm], offset: int = 0) -> Optional[Callable[[int, int], None]]:
    """A ``progress(done, total)`` callback for the native functions, moving ``b`` to
    ``offset + done`` of ``offset + total`` (None without a bar: the native code then reports
    nothing)."""
    if b is None:
        return None

    def report(done: int, total: int) -> None:
        if b.total != offset + total:
            b.total = offset + total
            b.refresh()
        b.update(offset + done - b.n)

    return report


def close(b: Any) -> None:
    if b is not None:
        b.close()
