"""Reading point files for the CLI: CSV (``x,y`` a line) or JSON (``{"points": [[x, y], ...]}``)."""

import csv
import json
import os

from ..engine.errors import ElasticaError


def read_points(path):
    """Points from a CSV or JSON file, as a list of (x, y); ElasticaError on a bad file."""
    if not os.path.exists(path):
        raise ElasticaError("no such file: %s" % path)
    with open(path, encoding="utf-8") as handle:
        text = handle.read()
    stripped = text.lstrip()
    if stripped.startswith("{") or stripped.startswith("["):
        try:
            data = json.loads(text)
        except json.JSONDecodeError as exc:
            raise ElasticaError("%s is not valid JSON: %s" % (path, exc)) from None
        pts = data.get("points") if isinstance(data, dict) else data
        if pts is None:
            raise ElasticaError('%s: JSON must be {"points": [[x, y], ...]}' % path)
        return pts
    rows = []
    for number, row in enumerate(csv.reader(text.splitlines()), start=1):
        cells = [c.strip() for c in row if c.strip()]
        if not cells or cells[0].startswith("#"):
            continue
        if len(cells) < 2:
            raise ElasticaError("%s line %d: expected x,y" % (path, number))
        try:
            rows.append((float(cells[0]), float(cells[1])))
        except ValueError:
            if rows:  # a header is allowed only before the data
                raise ElasticaError("%s line %d: not a number pair: %s"
                                    % (path, number, ",".join(cells))) from None
    return rows
