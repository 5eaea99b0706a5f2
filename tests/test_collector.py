"""The collector helpers: stages that make no cycles run with it off, their objects promoted."""

import gc

import pytest

from nonobtuse.collector import cycle_free, promote


@pytest.fixture
def collector_on():
    was = gc.isenabled()
    gc.enable()
    yield
    if not was:
        gc.disable()


def _generation_of(obj):
    for g in range(3):
        if any(o is obj for o in gc.get_objects(generation=g)):
            return g
    return None


def test_promote_moves_young_objects_to_the_oldest_generation(collector_on):
    young = [[]]  # a list holding a list: tracked by the collector
    assert _generation_of(young) == 0
    promote()
    assert _generation_of(young) == 2
    assert gc.get_freeze_count() == 0  # nothing left frozen


def test_cycle_free_turns_the_collector_off_and_back_on(collector_on):
    with cycle_free():
        assert not gc.isenabled()
        made = [[]]
    assert gc.isenabled()
    assert _generation_of(made) == 2


def test_cycle_free_nested_and_on_error(collector_on):
    with pytest.raises(RuntimeError), cycle_free():
        with cycle_free():
            pass
        assert not gc.isenabled()  # the inner one leaves it off
        raise RuntimeError("inside")
    assert gc.isenabled()


def test_cycle_free_leaves_a_disabled_collector_disabled(collector_on):
    gc.disable()
    try:
        with cycle_free():
            young = [[]]
        assert not gc.isenabled()
        assert _generation_of(young) == 0  # not promoted: the caller owns the collector
    finally:
        gc.enable()
