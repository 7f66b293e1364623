"""Coin3D nodes for plain coloured polylines (combs, previews)."""

from pivy import coin


def polylines_node(polylines, color=(0.85, 0.4, 0.1), width=1.5, matrix=None):
    """An SoSeparator drawing ``polylines`` (arrays of (x, y) rows, plane coordinates).

    ``matrix`` (a FreeCAD Matrix) places the plane; without it the node draws
    in the coordinates of the node it is added to.
    """
    sep = coin.SoSeparator()
    if matrix is not None:
        xf = coin.SoMatrixTransform()
        # FreeCAD matrices are row-major with column vectors; Coin's are the transpose
        m = matrix.A
        xf.matrix.setValue(coin.SbMatrix(*[m[c * 4 + r] for r in range(4) for c in range(4)]))
        sep.addChild(xf)
    style = coin.SoDrawStyle()
    style.lineWidth = width
    mat = coin.SoBaseColor()
    mat.rgb = color
    pick = coin.SoPickStyle()
    pick.style = coin.SoPickStyle.UNPICKABLE
    coords = coin.SoCoordinate3()
    lines = coin.SoLineSet()
    pts, counts = [], []
    for line in polylines:
        if len(line) >= 2:
            pts.extend((float(x), float(y), 0.0) for x, y in line)
            counts.append(len(line))
    coords.point.setValues(0, len(pts), pts)
    lines.numVertices.setValues(0, len(counts), counts)
    for node in (pick, style, mat, coords, lines):
        sep.addChild(node)
    return sep
