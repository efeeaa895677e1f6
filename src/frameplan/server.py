"""frameplan's HTTP service: the parser and the planners behind a small JSON API.

``frameplan serve`` runs it with uvicorn, on loopback unless told otherwise. The models
load once, when the app is created; requests are bounded in size (bytes and characters)
and in time; every error is JSON ``{"error": {"kind", "message"}}`` with a 4xx status for
bad requests and 503 when a request ran out of time. The routes:

- ``GET /v1/health``: whether the models are loaded, and what is served;
- ``POST /v1/parse``: ``{"id"?, "text" | "flow"}`` → frames and roles (as ``frameplan parse``);
- ``POST /v1/plan``: ``{"id"?, "text", "world"?, "robot"?, "session"?}`` → a plan (as
  ``frameplan plan --json``); ``world`` is a shipped world's name or a world object. A plan
  that needs an answer (status needs_clarification) names a ``session``; the next request
  with that session id sends the answer as its ``text``, and planning resumes. An unknown
  or expired session is a 404 error of kind ``session``.
"""

from __future__ import annotations

import asyncio
import json
import threading
import time
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from starlette.exceptions import HTTPException as StarletteHTTPException

from frameplan import __version__, api
from frameplan.errors import (
    FrameplanError,
    FrameplanInputError,
    KnowledgeFileError,
    PlanningInputError,
    SessionError,
    UnknownNameError,
    error,
)

#: Largest request body accepted, in bytes (a whole-home world fits many times over).
MAX_BODY_BYTES = 1_000_000
#: Seconds a request may take before it is answered with 503.
REQUEST_SECONDS = 30.0
ROBOTS = ("kejia", "extended")


class RequestError(FrameplanError, ValueError):
    """A request the service cannot take: its kind names the field or limit."""

    def __init__(self, message: str, kind: str = "request", status: int = 400) -> None:
        super().__init__(message)
        self.kind = kind
        self.status = status


@dataclass
class Service:
    """What the app serves: the parser, and one planner per robot (built on first use)."""

    parser: object
    planner_factory: Callable[[str], object] | None = None
    timeout: float = REQUEST_SECONDS
    started: float = field(default_factory=time.time)
    #: Shipped worlds by name, loaded on first use (one World each, so the planners' caches
    #: of a world are reused across requests).
    worlds: dict = field(default_factory=dict)
    #: One worker thread runs all model work: spaCy, clingo and the SQLite store are used
    #: from one thread, and on a robot's few cores queueing is as fast as interleaving.
    executor: ThreadPoolExecutor = field(
        default_factory=lambda: ThreadPoolExecutor(1, thread_name_prefix="frameplan"))
    #: Conversations with a question pending (in memory, bounded, expiring).
    sessions: object = field(default_factory=api.open_sessions)
    #: Shipped worlds by name, loaded once (the planner caches its grounding per world).
    worlds: dict = field(default_factory=dict)
    _planners: dict = field(default_factory=dict)
    _lock: threading.Lock = field(default_factory=threading.Lock)

    def planner(self, robot: str):
        if robot not in ROBOTS:
            raise RequestError(f"unknown robot {robot!r}; robots: {', '.join(ROBOTS)}",
                               kind="robot")
        with self._lock:
            if robot not in self._planners:
                if self.planner_factory is None:
                    raise RequestError("this service was started without planning",
                                       kind="planning", status=404)
                self._planners[robot] = self.planner_factory(robot)
            return self._planners[robot]


def default_service(*, planning: bool = True) -> Service:
    parser = api.load_semantic_parser()
    factory = None
    if planning:
        def factory(robot: str):
            return api.load_planner(robot=robot, parser=parser)
    service = Service(parser, factory)
    if planning:  # load now, in the worker thread, not on the first request
        service.executor.submit(service.planner, "kejia").result()
    return service


def create_app(service: Service | None = None) -> FastAPI:
    """The FastAPI app; ``service`` defaults to the shipped models (loaded here, once)."""
    service = service or default_service()
    app = FastAPI(title="frameplan", version=__version__,
                  description="Instructions to frame semantics and robot plans.")
    async def run(fn, *args):
        loop = asyncio.get_running_loop()
        try:
            return await asyncio.wait_for(loop.run_in_executor(service.executor, fn, *args),
                                          service.timeout)
        except TimeoutError:
            raise RequestError(f"the request took longer than {service.timeout:g} s",
                               kind="timeout", status=503) from None

    @app.middleware("http")
    async def limit_size(request: Request, call_next):
        length = request.headers.get("content-length")
        if length is not None and (not length.isdigit() or int(length) > MAX_BODY_BYTES):
            return _error(413, "size", f"the request body is over {MAX_BODY_BYTES:,} bytes")
        return await call_next(request)

    @app.exception_handler(RequestError)
    async def request_error(_: Request, exc: RequestError):
        return _error(exc.status, exc.kind, str(exc))

    @app.exception_handler(FrameplanError)
    async def frameplan_error(_: Request, exc: FrameplanError):
        status = 404 if isinstance(exc, UnknownNameError | SessionError) else 400
        return _error(status, _kind(exc), str(exc))

    @app.exception_handler(RequestValidationError)
    async def invalid(_: Request, exc: RequestValidationError):
        first = exc.errors()[0] if exc.errors() else {}
        where = ".".join(str(p) for p in first.get("loc", ()) if p != "body")
        return _error(400, "request", f"{where or 'body'}: {first.get('msg', 'invalid')}")

    @app.exception_handler(StarletteHTTPException)
    async def http_error(_: Request, exc: StarletteHTTPException):
        return _error(exc.status_code, "http", str(exc.detail))

    @app.get("/v1/health")
    async def health():
        return {"status": "ok", "version": __version__, "robots": list(ROBOTS),
                "planning": service.planner_factory is not None,
                "uptime_seconds": round(time.time() - service.started, 1)}

    @app.post("/v1/parse")
    async def parse(request: Request):
        body = await _json_body(request)
        _known_fields(body, ("id", "text", "flow"))
        parse_request = api.parse_parse_request(body)
        return await run(api.parse_instruction, service.parser, parse_request)

    @app.post("/v1/plan")
    async def plan(request: Request):
        body = await _json_body(request)
        _known_fields(body, ("id", "text", "world", "robot", "session"))
        robot = body.get("robot", "kejia")
        if not isinstance(robot, str):
            raise RequestError("'robot' must be a robot's name", kind="robot")
        session = body.get("session")
        if session is not None:
            if not isinstance(session, str) or not session:
                raise RequestError("'session' must be the session id a question gave",
                                   kind="session")
            known = service.sessions.get(session).robot
            if "robot" in body and robot != known:
                raise RequestError(f"session {session!r} plans for robot {known!r}",
                                   kind="robot")
            robot = known
        world = body.get("world")
        line = {k: body[k] for k in ("id", "text") if k in body}
        if isinstance(world, str):
            if world not in api.shipped_worlds():  # never a path on the server
                raise RequestError(f"unknown world {world!r}; shipped worlds: "
                                   f"{', '.join(api.shipped_worlds())} (or post a world "
                                   "object)", kind="world")
            line["world"] = world
        plan_request = api.parse_plan_request(line)
        planner = await run(service.planner, robot)
        if world is not None and not isinstance(world, str | dict):
            raise RequestError("'world' must be a shipped world's name or a world object",
                               kind="world")
        posted = world if isinstance(world, dict) else None
        return await run(_plan, planner, service, plan_request, posted, session)

    return app


def _plan(planner, service: Service, plan_request, posted: dict | None, session):
    """Plan in the model thread; a posted world is validated there too (a big one takes a
    while), with the planner's taxonomy."""
    world = plan_request.world
    if posted is not None:
        from frameplan.planning.world import world_from_dict

        world = world_from_dict(posted, "<request world>", planner.taxonomy)
    plan, session = api.plan_turn(planner, service.sessions, plan_request.text,
                                  session=session, world=world, worlds=service.worlds)
    return plan.as_dict(plan_request.id, session)


async def _json_body(request: Request):
    raw = await request.body()
    if len(raw) > MAX_BODY_BYTES:
        raise RequestError(f"the request body is over {MAX_BODY_BYTES:,} bytes", kind="size",
                           status=413)
    try:
        return json.loads(raw, parse_constant=_not_json, parse_float=_finite)
    except (ValueError, UnicodeDecodeError) as exc:
        raise RequestError(f"the body is not JSON: {exc}", kind="json") from None
    except RecursionError:  # json gives up on arrays or objects nested thousands deep
        raise RequestError("the body is nested too deeply", kind="json") from None


def _not_json(name: str):
    """NaN and Infinity, which Python's json reads but JSON has not (and the answer, which
    echoes the id, could not be written)."""
    raise ValueError(f"{name} is not a JSON value")


def _finite(text: str) -> float:
    value = float(text)
    if value in (float("inf"), float("-inf")):
        raise ValueError(f"{text} is out of the range of a float")
    return value


def _known_fields(body: object, fields: tuple[str, ...]) -> None:
    if not isinstance(body, dict):
        raise RequestError("expected a JSON object with fields " + ", ".join(fields))
    unknown = sorted(set(body) - set(fields))
    if unknown:
        raise RequestError(f"unknown field {unknown[0]!r}; fields are {', '.join(fields)}")


def _kind(exc: FrameplanError) -> str:
    """The error's kind by its class, the nearest known base first (a world file's own
    error class is a KnowledgeFileError)."""
    kinds = {FrameplanInputError: "request", UnknownNameError: "unknown",
             SessionError: "session", KnowledgeFileError: "world",
             PlanningInputError: "planning"}
    return next((kinds[c] for c in type(exc).__mro__ if c in kinds), "error")


def _error(status: int, kind: str, message: str) -> JSONResponse:
    return JSONResponse({"error": {"kind": kind, "message": message}}, status_code=status)


def serve(host: str = "127.0.0.1", port: int = 8080, *, planning: bool = True,
          ready: Callable[[], None] | None = None) -> None:
    """Run the service with uvicorn until interrupted. The address is taken before the
    models load, so that one in use fails at once (E801); ``ready`` is called when
    requests can be served."""
    import uvicorn

    sock = listening_socket(host, port)
    try:
        app = create_app(default_service(planning=planning))
        if ready is not None:
            ready()
        uvicorn.Server(uvicorn.Config(app, log_level="warning")).run(sockets=[sock])
    finally:
        sock.close()


def listening_socket(host: str, port: int):
    """A TCP socket bound to ``host``:``port``, or FrameplanInputError E801 saying why
    not (in use, no such address, not allowed)."""
    import socket

    sock = None
    try:
        family, kind, proto, _, address = socket.getaddrinfo(
            host, port, type=socket.SOCK_STREAM, flags=socket.AI_PASSIVE)[0]
        sock = socket.socket(family, kind, proto)
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)  # as uvicorn does
        sock.bind(address)
        sock.listen(2048)
    except OSError as exc:
        if sock is not None:
            sock.close()
        raise error(FrameplanInputError, "E801", host=host, port=port,
                    reason=exc.strerror or exc) from None
    return sock
