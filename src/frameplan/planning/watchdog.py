"""A deadline for clingo's synchronous solve calls.

Solving in clingo's async mode starts a thread and hands control back and forth for every
call; on a busy machine each hand-off waits for a core, which made a 2-step plan take
several milliseconds of wall clock in solve calls that use a fraction of one. Solving
synchronously is as fast as the search itself; the deadline is kept by one long-lived
thread that calls ``Control.interrupt`` (thread-safe; a call between two solves stops the
next one at its start) once a watched control's time is up. The thread looks at least
once a second, and is woken only for a deadline sooner than its next look: waking it
for every control (tens a second in a batch) cost it a few percent of a core, and the
planning thread a hand-over of the interpreter lock each time.
"""

from __future__ import annotations

import itertools
import os
import threading
import time

import clingo


class Watchdog:
    """Interrupts watched controls at their deadlines (``time.perf_counter`` seconds)."""

    def __init__(self) -> None:
        self._forget()

    def watch(self, ctl: clingo.Control, deadline: float) -> int:
        """Start watching ``ctl``; call ``release`` with the token before dropping it."""
        with self._cond:
            token = next(self._ids)
            self._jobs[token] = (deadline, ctl)
            if self._thread is None:
                self._thread = threading.Thread(target=self._run, name="clingo-watchdog",
                                                daemon=True)
                self._thread.start()
            elif deadline < self._wake_at:
                self._cond.notify()  # it would look too late
        return token

    def release(self, token: int) -> None:
        with self._cond:
            self._jobs.pop(token, None)

    def _forget(self) -> None:
        """Nothing watched, no thread. Also in a forked child (a batch worker): the
        parent's thread did not come along, and the lock may have been held by it at the
        fork, so it starts afresh. Without this the child's deadlines were never kept, and
        its first watch could wait forever."""
        self._cond = threading.Condition()
        self._jobs: dict[int, tuple[float, clingo.Control]] = {}
        self._ids = itertools.count()
        self._thread: threading.Thread | None = None
        self._wake_at = 0.0  # when the thread looks next (before it started: 0, no wake-up)

    def _run(self) -> None:
        with self._cond:
            while True:
                now = time.perf_counter()
                for token, (deadline, ctl) in list(self._jobs.items()):
                    if deadline <= now:
                        ctl.interrupt()  # under the lock: release cannot free it meanwhile
                        # again soon, in case the overrun was in grounding, between solves
                        self._jobs[token] = (now + 0.01, ctl)
                soonest = min((d for d, _ in self._jobs.values()), default=now + _LOOK)
                self._wake_at = min(soonest, now + _LOOK)
                self._cond.wait(max(0.0, self._wake_at - now))


_LOOK = 1.0  # seconds between the thread's looks at most

#: The process's watchdog (its thread starts with the first watched control).
WATCHDOG = Watchdog()
if hasattr(os, "register_at_fork"):
    os.register_at_fork(after_in_child=WATCHDOG._forget)
