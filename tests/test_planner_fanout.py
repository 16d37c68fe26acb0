"""The fan-out helper: inherited inputs, results in order, shared objects travelling as references."""

from __future__ import annotations

import threading

import pytest

from runtime.planner import fanout


class Holder:
    """Something that refers to a shared object (as a Game refers to its players' views)."""

    def __init__(self, shared: object, value: int) -> None:
        self.shared = shared
        self.value = value


def test_pack_writes_shared_objects_as_references() -> None:
    lock = threading.Lock()  # cannot be pickled: it must travel as its key
    shared = {"boxing": lock}
    back = fanout.unpack(fanout.pack([Holder(lock, 3), Holder(lock, 4)], shared), shared)
    assert [h.value for h in back] == [3, 4]
    assert all(h.shared is lock for h in back)
    other = threading.Lock()
    assert fanout.unpack(fanout.pack(Holder(lock, 5), shared), {"boxing": other}).shared is other


def test_fan_out_keeps_the_order_and_reports_each_item() -> None:
    big = list(range(1000))  # reaches the workers by fork: the closure is never pickled
    done: list[int] = []
    out = fanout.fan_out(lambda k: sum(big[:k]), [5, 1, 30, 2], workers=2, on_done=lambda k, _r: done.append(k))
    assert out == [10, 0, 435, 1]
    assert sorted(done) == [0, 1, 2, 3]


def test_one_worker_works_here() -> None:
    seen: list[tuple[int, int]] = []
    assert fanout.fan_out(lambda x: x * x, [3, 4], workers=1, on_done=lambda k, r: seen.append((k, r))) == [9, 16]
    assert seen == [(0, 9), (1, 16)]


def _add(inherited: dict[str, int], x: int) -> int:
    return inherited["offset"] + x


@pytest.mark.skipif(not fanout.available(), reason="needs the fork start method")
def test_workers_inherit_what_they_were_given() -> None:
    with fanout.Workers(2, {"offset": 100}) as pool:
        assert [f.result() for f in [pool.submit(_add, k) for k in range(3)]] == [100, 101, 102]
    assert not fanout._INHERITED
