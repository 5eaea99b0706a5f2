"""Two halves of a job at once: one in a forked child process, one here.

The collapse of a big mesh (:mod:`.triangulation.halves`) and the later
levels of a big subdivision (:func:`.packing.pack._subdivide`) hold the GIL,
so threads do not help them; their halves are independent, so a child forked
for one of them does.  Whether a child runs changes nothing but the time:
the callers cut their work the same either way, and :func:`beside` redoes the
child's half here, after this one, when there is no child or it failed.
"""

from __future__ import annotations

import os
import pickle
import signal
import threading
from dataclasses import dataclass
from typing import Any

#: False: never fork (every half runs here, one after the other)
ENABLED = True


def usable():
    """Whether a child can run beside this process: two cores, ``os.fork``, one thread.

    A fork copies only the calling thread: with other Python threads alive (a
    Jupyter kernel's, say) a lock one of them holds would stay locked in the
    child, so then the halves run here.
    """
    return ENABLED and _two_cores() and hasattr(os, "fork") and threading.active_count() == 1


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
    try:
        mine = here()
    except BaseException:
        if child is not None:  # it would wait for a reader for ever
            _stop(child)
        raise
    if child is not None:
        ok, theirs = _finish(child)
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


def _finish(child):
    """(True, the child's answer), or (False, None) when it failed or died."""
    try:
        ok, value = pickle.load(child.pipe)
    except (EOFError, OSError, pickle.UnpicklingError):
        ok, value = False, None
    finally:
        child.pipe.close()
        _, status = os.waitpid(child.pid, 0)
        child.exitcode = os.waitstatus_to_exitcode(status)
    return (True, value) if ok else (False, None)


def _stop(child):
    os.kill(child.pid, signal.SIGKILL)
    child.pipe.close()
    os.waitpid(child.pid, 0)
