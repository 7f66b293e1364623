"""Reading point files for the CLI: CSV (``x,y`` a line) or JSON (``{"points": [[x, y], ...]}``).

Every unreadable file gets its own one-line ElasticaError: a missing, empty
or oversized file, binary data, an encoding other than UTF-8/UTF-16 (a
byte-order mark is accepted), a header without data, decimal commas,
invalid or too deeply nested JSON, fields too long to be numbers.  The CSV
is split by hand (no ``csv`` module): its field size limit raised on long
fields.
"""

import json
import os
import re

from ..engine.errors import ElasticaError

#: the largest points file read (bytes); 2 million points of CSV are ~80 MB
MAX_FILE_BYTES = 256 * 1024 * 1024
#: the longest field taken for a number (a double needs ~25 characters)
MAX_FIELD = 100
#: a decimal comma: "1,5;2,25" or "1,5 2,25"
_DECIMAL_COMMA = re.compile(r"^\s*[-+]?\d+,\d+\s*[;\t ]\s*[-+]?\d+,\d+\s*$")


def _decode(path, data):
    """The text of a file's bytes: UTF-8 (a BOM is dropped) or UTF-16 with a BOM."""
    if data.startswith(b"\xef\xbb\xbf"):
        data = data[3:]
    elif data.startswith((b"\xff\xfe", b"\xfe\xff")):
        try:
            return data.decode("utf-16")
        except UnicodeDecodeError:
            raise ElasticaError("%s: not valid UTF-16 text" % path) from None
    if b"\x00" in data:
        raise ElasticaError("%s is not a text file (it holds binary data, NUL bytes at byte %d); "
                            "points files are CSV or JSON text" % (path, data.index(b"\x00")))
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ElasticaError("%s is not UTF-8 text (undecodable byte at position %d); save it "
                            "as UTF-8 CSV or JSON" % (path, exc.start)) from None


def read_points(path):
    """Points from a CSV or JSON file, as a list of (x, y); ElasticaError on a bad file."""
    if not os.path.exists(path):
        raise ElasticaError("no such file: %s" % path)
    if os.path.isdir(path):
        raise ElasticaError("%s is a directory, not a points file" % path)
    size = os.path.getsize(path)
    if size > MAX_FILE_BYTES:
        raise ElasticaError("%s is too large (%d bytes; at most %d are read)"
                            % (path, size, MAX_FILE_BYTES))
    with open(path, "rb") as handle:
        text = _decode(path, handle.read(MAX_FILE_BYTES + 1))
    stripped = text.strip()
    if not stripped:
        raise ElasticaError("%s is empty: it holds no points" % path)
    if stripped[0] in "{[":
        return _json_points(path, text)
    return _csv_points(path, text)


def _json_points(path, text):
    try:
        data = json.loads(text)
    except RecursionError:
        raise ElasticaError("%s: JSON nested too deeply to read" % path) from None
    except ValueError as exc:   # JSONDecodeError, or an integer of more than 4300 digits
        raise ElasticaError("%s is not valid JSON: %s" % (path, str(exc).splitlines()[0])) \
            from None
    pts = data.get("points") if isinstance(data, dict) else data
    if pts is None:
        raise ElasticaError('%s: JSON must be {"points": [[x, y], ...]}' % path)
    if isinstance(pts, list) and not pts:
        raise ElasticaError("%s: the points list is empty" % path)
    return pts


def _number(path, number, cell):
    if len(cell) > MAX_FIELD:
        raise ElasticaError("%s line %d: a field of %d characters is not a number"
                            % (path, number, len(cell)))
    try:
        return float(cell)
    except ValueError:
        return None


def _csv_points(path, text):
    rows = []
    header = False
    for number, line in enumerate(text.splitlines(), start=1):
        line = line.strip()
        if not line or line.startswith("#"):
            continue
        if _DECIMAL_COMMA.match(line):
            raise ElasticaError("%s line %d: %r looks like decimal commas; write x,y with a "
                                "decimal point (1.5,2.25)" % (path, number, line[:40]))
        # quoted cells ("1.5","2") as spreadsheets write them
        cells = [c.strip().strip('"').strip() for c in line.split(",") if c.strip()]
        if len(cells) < 2:
            raise ElasticaError("%s line %d: expected x,y, got %r" % (path, number, line[:40]))
        x, y = (_number(path, number, c) for c in cells[:2])
        if x is None or y is None:
            if rows:  # header lines are allowed only before the data
                raise ElasticaError("%s line %d: not a number pair: %s"
                                    % (path, number, ",".join(cells)[:60]))
            header = True
            continue
        rows.append((x, y))
    if not rows:
        raise ElasticaError("%s holds no data rows%s" % (path, " (only a header)" if header
                                                          else ""))
    return rows
