"""Turns of a conversation with the planner: a question asked, its answer, planning resumed.

A plan that needs an answer (status needs_clarification) opens a session. The next turn
in that session is the answer: it is resolved against the question by the planner's own
grounding, and the original instruction is planned again with every answer so far bound,
which may plan, fail, or ask the next question. An answer that fits no option, or several,
asks again (with a note, or with fewer options). Once nothing is pending, a turn in the
session is a new instruction. Sessions live in memory, bounded in number, and expire a
while after their last turn; the CLI and the HTTP service share this code.
"""

from __future__ import annotations

import secrets
import threading
import time
from collections import OrderedDict
from collections.abc import Callable
from dataclasses import dataclass, field, replace

from frameplan.errors import SessionError, error
from frameplan.planning.global_plan import Answer, Clarification, GlobalPlan, RoleKey
from frameplan.planning.world import World

#: Seconds a session lives after its last turn, and how many are kept at most.
SESSION_SECONDS = 600.0
MAX_SESSIONS = 1000


@dataclass
class Session:
    """One conversation: the instruction being planned, the answers so far, the question
    pending and the last plan."""

    id: str
    robot: str
    world: World | None = None
    text: str = ""
    kind: str | None = None
    answers: dict[RoleKey, Answer] = field(default_factory=dict)
    pending: Clarification | None = None
    last: GlobalPlan | None = None
    used: float = 0.0


class SessionStore:
    """Sessions by id, in memory: at most ``capacity`` (the least recently used go first),
    each forgotten ``seconds`` after its last turn. Safe to use from several threads."""

    def __init__(self, seconds: float = SESSION_SECONDS, capacity: int = MAX_SESSIONS,
                 clock: Callable[[], float] = time.monotonic) -> None:
        if seconds <= 0 or capacity < 1:
            raise ValueError("sessions need a positive lifetime and capacity")
        self.seconds = seconds
        self.capacity = capacity
        self._clock = clock
        self._sessions: OrderedDict[str, Session] = OrderedDict()
        self._lock = threading.Lock()

    def __len__(self) -> int:
        with self._lock:
            self._expire()
            return len(self._sessions)

    def open(self, robot: str) -> Session:
        """A new session with an id no one can guess."""
        with self._lock:
            self._expire()
            while len(self._sessions) >= self.capacity:
                self._sessions.popitem(last=False)
            session = Session(secrets.token_urlsafe(12), robot, used=self._clock())
            self._sessions[session.id] = session
            return session

    def get(self, session_id: str) -> Session:
        """The session, its lifetime renewed; SessionError (E712) when it is unknown or
        expired."""
        with self._lock:
            self._expire()
            session = self._sessions.get(session_id)
            if session is None:
                raise error(SessionError, "E712", session=session_id, seconds=self.seconds)
            session.used = self._clock()
            self._sessions.move_to_end(session_id)
            return session

    def close(self, session_id: str) -> None:
        with self._lock:
            self._sessions.pop(session_id, None)

    def _expire(self) -> None:
        limit = self._clock() - self.seconds
        while self._sessions:
            oldest = next(iter(self._sessions.values()))
            if oldest.used > limit:
                break
            self._sessions.popitem(last=False)


def turn(planner, sessions: SessionStore, text: str, *, session: str | None = None,
         world: World | None = None, kind: str | None = None) -> tuple[GlobalPlan, str | None]:
    """One turn: ``text`` is an instruction, or the answer to the question the session
    ``session`` is waiting on. Returns the plan and the session id (a new session when a
    plan without one asks a question; None when nothing is pending without a session)."""
    if session is None:
        plan = planner.plan(text, world, kind=kind)
        if plan.clarification is None:
            return plan, None
        opened = sessions.open(planner.robot.name)
        _pending(opened, plan, text, world, kind, {})
        return plan, opened.id
    current = sessions.get(session)
    if current.pending is None:  # a new instruction in the same conversation
        plan = planner.plan(text, world or current.world, kind=kind)
        _pending(current, plan, text, world or current.world, kind, {})
        return plan, current.id
    resolved = planner.resolve(current.pending, text, current.world)
    if isinstance(resolved, Clarification):  # asked again: fewer options, or a note
        current.pending = resolved
        current.last = replace(current.last, clarification=resolved)
        return current.last, current.id
    answers = {**current.answers, current.pending.key: resolved}
    plan = planner.plan(current.text, current.world, kind=current.kind, answers=answers)
    _pending(current, plan, current.text, current.world, current.kind, answers)
    return plan, current.id


def _pending(session: Session, plan: GlobalPlan, text: str, world: World | None,
             kind: str | None, answers: dict[RoleKey, Answer]) -> None:
    session.text, session.world, session.kind = text, world, kind
    session.answers = answers
    session.pending = plan.clarification
    session.last = plan
