"""Two halves of a job at once: one in a forked child process, one here.

The collapse of a big mesh (:mod:`.triangulation.halves`) and the later
levels of a big subdivision (:func:`.packing.pack._subdivide`) hold the GIL,
so threads do not help them; their halves are independent, so a child forked
for one of them does.  Whether a child runs changes nothing but the time:
the callers cut their work the same either way, and :func:`beside` redoes the
child's half here, after this one, when there is no child (not Linux, one
core, other Python threads, :data:`ENABLED` False) or it failed: died, raised,
or did not answer in time (:data:`PATIENCE_S`, :data:`PATIENCE`: a hang is
never waited out).
"""

from __future__ import annotations

import os
import pickle
import select
import signal
import sys
import threading
import time
from dataclasses import dataclass
from typing import Any

#: False: never fork (every half runs here, one after the other)
ENABLED = True
#: a child is given this many seconds, plus PATIENCE times what this process's
#: half took, to start answering; then it is killed and its half done here
PATIENCE_S = 60.0
PATIENCE = 4.0


def usable():
    """Whether a child can run beside this process: two cores, ``os.fork``, one thread.

    A fork copies only the calling thread: with other Python threads alive (a
    Jupyter kernel's, say) a lock one of them holds would stay locked in the
    child, so then the halves run here.
    """
    return ENABLED and _two_cores() and _fork_safe() and threading.active_count() == 1


def _fork_safe():
    # Linux only: on macOS a forked child may hang in the system's BLAS or
    # Objective-C runtime, and Windows has no fork
    return sys.platform.startswith("linux") and hasattr(os, "fork")


def _two_cores():
    try:
        return len(os.sched_getaffinity(0)) >= 2
    except AttributeError:  # not on Linux
        return (os.cpu_count() or 1) >= 2


def beside(there, here):
    """``(there(), here(), redone)``: ``there`` in a child when :func:`usable`.

    ``here`` runs in this process first; ``there`` runs in the child at the
    same time, or here after ``here`` (``redone`` True) when there is no child
    or it failed (killed, out of memory, an exception: raised again here).
    An exception in ``here`` kills the child.
    """
    child = _start(there) if usable() else None
    started = time.perf_counter()
    try:
        mine = here()
    except BaseException:
        if child is not None:  # it would wait for a reader for ever
            _stop(child)
        raise
    if child is not None:
        # a child that takes far longer than this half did is stuck: killed, redone
        patience = PATIENCE_S + PATIENCE * (time.perf_counter() - started)
        ok, theirs = _finish(child, patience)
        if ok:
            return theirs, mine, False
    return there(), mine, True


@dataclass
class Child:
    """A forked child: its pid, the read end of its pipe, and (once reaped) its exit code."""

    pid: int
    pipe: Any
    exitcode: int | None = None


def _start(job):
    """Fork a child that calls ``job()`` and pickles the answer into a pipe (None: no fork).

    ``os.fork`` rather than :mod:`multiprocessing`, whose daemonic processes (a
    benchmark's, a pool's) may not have children.
    """
    read, write = os.pipe()
    try:
        pid = os.fork()
    except OSError:
        os.close(read)
        os.close(write)
        return None
    if pid == 0:  # the child: answer, and leave without the parent's clean-up
        code = 1
        try:
            os.close(read)
            with os.fdopen(write, "wb") as out:
                _answer(job, out)
            code = 0
        finally:
            os._exit(code)
    os.close(write)
    return Child(pid, os.fdopen(read, "rb"))


def _answer(job, out):
    try:
        answer = (True, job())
    except BaseException as exc:  # the parent redoes the work, and meets it again
        answer = (False, repr(exc))
    pickle.dump(answer, out, protocol=pickle.HIGHEST_PROTOCOL)


def _finish(child, patience=None):
    """(True, the child's answer), or (False, None) when it failed, died, or sent
    nothing for ``patience`` seconds (then it is killed)."""
    try:
        ready, _, _ = select.select([child.pipe], [], [], patience)
        if not ready:
            _kill(child)
            raise EOFError("no answer in time")
        ok, value = pickle.load(child.pipe)
    except (EOFError, OSError, pickle.UnpicklingError):
        ok, value = False, None
    finally:
        child.pipe.close()
        _reap(child)
    return (True, value) if ok else (False, None)


def _reap(child):
    try:
        _, status = os.waitpid(child.pid, 0)
    except ChildProcessError:  # reaped already (SIGCHLD ignored by the application)
        return
    child.exitcode = os.waitstatus_to_exitcode(status)


def _stop(child):
    _kill(child)
    child.pipe.close()
    _reap(child)


def _kill(child):
    try:
        os.kill(child.pid, signal.SIGKILL)
    except ProcessLookupError:  # gone already
        pass
