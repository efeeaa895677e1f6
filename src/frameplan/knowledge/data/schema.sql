-- frameplan knowledge store, schema version 1.
-- A task row is one decomposition (OMICS Tasks/Steps tuple): a title with ordered steps.
-- A help row is one OMICS Help tuple: a desire and a task that meets it.
CREATE TABLE IF NOT EXISTS meta (
    key   TEXT PRIMARY KEY,
    value TEXT NOT NULL
);
CREATE TABLE IF NOT EXISTS source (
    id           INTEGER PRIMARY KEY,
    format       TEXT NOT NULL,
    path         TEXT NOT NULL,
    sha256       TEXT NOT NULL,
    licence      TEXT NOT NULL DEFAULT '',
    imported_at  TEXT NOT NULL,
    records_read INTEGER NOT NULL DEFAULT 0,
    duplicates   INTEGER NOT NULL DEFAULT 0,
    UNIQUE (format, sha256)
);
CREATE INDEX IF NOT EXISTS source_path ON source(format, path);
CREATE TABLE IF NOT EXISTS task (
    id          INTEGER PRIMARY KEY,
    source_id   INTEGER NOT NULL REFERENCES source(id) ON DELETE CASCADE,
    title       TEXT NOT NULL,
    norm        TEXT NOT NULL,
    description TEXT NOT NULL DEFAULT '',
    ext_id      TEXT,
    line        INTEGER
);
CREATE INDEX IF NOT EXISTS task_title  ON task(title);
CREATE INDEX IF NOT EXISTS task_norm   ON task(norm);
CREATE INDEX IF NOT EXISTS task_source ON task(source_id);
CREATE TABLE IF NOT EXISTS step (
    task_id  INTEGER NOT NULL REFERENCES task(id) ON DELETE CASCADE,
    position INTEGER NOT NULL,
    text     TEXT NOT NULL,
    norm     TEXT NOT NULL,
    kind     TEXT NOT NULL DEFAULT 'step',  -- step | prerequisite | first | last
    script   TEXT,                          -- the source's own form, e.g. "[Walk] <kitchen> (1)"
    PRIMARY KEY (task_id, position)
) WITHOUT ROWID;
CREATE INDEX IF NOT EXISTS step_norm ON step(norm);
CREATE TABLE IF NOT EXISTS help (
    id          INTEGER PRIMARY KEY,
    source_id   INTEGER NOT NULL REFERENCES source(id) ON DELETE CASCADE,
    desire      TEXT NOT NULL,
    desire_norm TEXT NOT NULL,
    task        TEXT NOT NULL,
    task_norm   TEXT NOT NULL,
    relation    TEXT NOT NULL DEFAULT '',
    line        INTEGER
);
CREATE INDEX IF NOT EXISTS help_desire      ON help(desire);
CREATE INDEX IF NOT EXISTS help_desire_norm ON help(desire_norm);
CREATE INDEX IF NOT EXISTS help_task_norm   ON help(task_norm);
CREATE INDEX IF NOT EXISTS help_source      ON help(source_id);
-- Parses of the store's texts (task titles, desires) by a parser fingerprint: an index the
-- planner fills as it parses them, so that a new process does not parse them again.
CREATE TABLE IF NOT EXISTS parse (
    fingerprint TEXT NOT NULL,
    text        TEXT NOT NULL,
    parse       BLOB NOT NULL,  -- zlib-compressed JSON
    PRIMARY KEY (fingerprint, text)
) WITHOUT ROWID;
