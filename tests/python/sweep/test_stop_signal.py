"""SIGTERM and SIGHUP (and Ctrl-C while trials run) stop a sweep through
runner.StopSignal: the handler only records the signal and the run loop
raises runner.Stopped within a second.  A handler that raised itself could
be run inside a finaliser (Dask's futures have them), where Python prints
and drops the exception."""
from __future__ import annotations

import gc
import signal

import pytest

from sweep import runner


class SignalledOnCollection:
    def __init__(self, signum):
        self.signum = signum

    def __del__(self):
        signal.raise_signal(self.signum)


@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGHUP])
def test_a_signal_arriving_in_a_finaliser_still_stops_the_run(signum):
    stop = runner.StopSignal()
    previous = signal.signal(signum, stop)
    try:
        stop.check()  # nothing recorded yet
        x = SignalledOnCollection(signum)
        x.self = x  # a cycle: only the collector frees it, as Dask's futures are freed
        del x
        gc.collect()
        with pytest.raises(runner.Stopped) as got:
            stop.check()
    finally:
        signal.signal(signum, previous)
    assert got.value.code == 128 + signum
    assert got.value.why == f"stopped by {signal.Signals(signum).name}"


def test_the_first_of_two_signals_is_the_one_said():
    stop = runner.StopSignal()
    stop(signal.SIGHUP, None)
    stop(signal.SIGTERM, None)
    assert stop.stopped().why == "stopped by SIGHUP" and stop.stopped().code == 129


def test_ctrl_c_recorded_while_trials_run_is_an_interruption():
    stop = runner.StopSignal()
    stop(signal.SIGINT, None)
    assert stop.stopped().why == "interrupted" and stop.stopped().code == 130
