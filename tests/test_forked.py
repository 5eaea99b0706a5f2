"""A half of a job in a forked child (nonobtuse.forked.beside).

The answer must not depend on whether a child ran: each test compares
``beside`` with the child against the same calls made here.
"""

from __future__ import annotations

import os

import numpy as np
import pytest

from nonobtuse import forked


@pytest.fixture
def two_cores(monkeypatch):
    monkeypatch.setattr(forked, "_two_cores", lambda: True)
    children = []
    real_start = forked._start

    def start(job):
        child = real_start(job)
        children.append(child)
        return child

    monkeypatch.setattr(forked, "_start", start)
    return children


def test_the_child_answers_and_this_process_does_the_other_half(two_cores):
    parent = os.getpid()
    there, here, redone = forked.beside(
        lambda: (os.getpid(), np.arange(5) ** 2), lambda: (os.getpid(), "here")
    )
    assert not redone and here == (parent, "here")
    assert there[0] != parent and there[0] == two_cores[0].pid
    assert np.array_equal(there[1], np.arange(5) ** 2)
    assert two_cores[0].exitcode == 0


def test_without_a_second_core_both_halves_run_here(two_cores, monkeypatch):
    monkeypatch.setattr(forked, "_two_cores", lambda: False)
    order = []
    there, here, redone = forked.beside(
        lambda: order.append("there") or os.getpid(), lambda: order.append("here") or 2
    )
    assert redone and there == os.getpid() and here == 2
    # here first, then the other half: callers that number their work rely on it
    assert order == ["here", "there"] and not two_cores


def test_disabled_or_with_threads_alive_there_is_no_child(two_cores, monkeypatch):
    monkeypatch.setattr(forked, "ENABLED", False)
    assert not forked.usable()
    monkeypatch.setattr(forked, "ENABLED", True)
    assert forked.usable()
    monkeypatch.setattr(forked.threading, "active_count", lambda: 3)
    assert not forked.usable()
    assert forked.beside(lambda: 1, lambda: 2) == (1, 2, True) and not two_cores


def test_a_child_that_dies_is_redone_here(two_cores, monkeypatch):
    monkeypatch.setattr(forked, "_answer", lambda job, out: os._exit(3))
    parent = os.getpid()
    there, here, redone = forked.beside(os.getpid, lambda: "here")
    assert redone and there == parent and two_cores[0].exitcode == 3


def test_a_child_that_raises_is_redone_here_and_raises_here_too(two_cores):
    parent = os.getpid()
    calls = []

    def job():
        calls.append(os.getpid())
        if os.getpid() != parent:
            raise MemoryError("the child's")
        return "redone"

    assert forked.beside(job, lambda: "here") == ("redone", "here", True)
    assert two_cores[0].exitcode == 0 and calls == [parent]

    def always():
        raise ValueError("no disk")

    with pytest.raises(ValueError, match="no disk"):
        forked.beside(always, lambda: "here")


def test_an_interrupted_parent_kills_and_reaps_its_child(two_cores):
    def here():
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        forked.beside(lambda: np.zeros(10**7), here)
    # reaped: its pid is no longer a child of ours
    with pytest.raises(ChildProcessError):
        os.waitpid(two_cores[0].pid, 0)


def test_a_stuck_child_is_killed_and_its_half_redone_here(two_cores, monkeypatch):
    import time

    monkeypatch.setattr(forked, "PATIENCE_S", 0.5)
    monkeypatch.setattr(forked, "PATIENCE", 0.0)
    parent = os.getpid()

    def job():
        if os.getpid() != parent:
            time.sleep(60)  # stuck (a lock held at the fork, say)
        return "redone"

    started = time.perf_counter()
    assert forked.beside(job, lambda: "here") == ("redone", "here", True)
    assert time.perf_counter() - started < 30
    assert two_cores[0].exitcode == -9  # killed


def test_children_only_on_linux(monkeypatch):
    monkeypatch.setattr(forked, "_two_cores", lambda: True)
    monkeypatch.setattr(forked.sys, "platform", "darwin")
    assert not forked.usable()
    monkeypatch.setattr(forked.sys, "platform", "linux")
    assert forked.usable() == hasattr(os, "fork")


def test_with_sigchld_ignored_the_children_reap_themselves(two_cores):
    import signal

    before = signal.signal(signal.SIGCHLD, signal.SIG_IGN)
    try:
        there, here, redone = forked.beside(lambda: np.arange(3), lambda: "here")
    finally:
        signal.signal(signal.SIGCHLD, before)
    assert not redone and here == "here" and np.array_equal(there, np.arange(3))
