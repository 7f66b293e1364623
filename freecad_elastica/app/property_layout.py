"""Where a feature's properties show in the property editor, and in which unit.

``retype`` gives the properties of older documents their current type (a
float that is a length becomes an ``App::PropertyLength``, shown and typed
with its unit: a tolerance of 0.001 mm reads "1.00 µm", not "0.00"), keeping
value, group and tooltip.  ``regroup`` moves properties into their group;
``show`` hides the ones that do not apply and keeps results read-only.
Reading a length property gives a ``Quantity``: ``float(q)`` or ``q.Value``
is the number in mm.
"""

#: property types that carry a unit
UNIT_TYPES = ("App::PropertyLength", "App::PropertyDistance", "App::PropertyAngle")


def unit_types(rows):
    """name -> type of the rows (type, name, ...) whose type carries a unit."""
    return {row[1]: row[0] for row in rows if row[0] in UNIT_TYPES}


def retype(obj, types):
    """Give every property named in ``types`` (name -> type id) that type, keeping its value."""
    for name, typ in types.items():
        if name not in obj.PropertiesList or obj.getTypeIdOfProperty(name) == typ:
            continue
        value = float(getattr(obj, name))
        group, tip = obj.getGroupOfProperty(name), obj.getDocumentationOfProperty(name)
        obj.removeProperty(name)
        obj.addProperty(typ, name, group, tip)
        setattr(obj, name, max(value, 0.0) if typ == "App::PropertyLength" else value)


def regroup(obj, groups):
    """Put each property of ``groups`` (name -> group) into its group."""
    if not hasattr(obj, "setGroupOfProperty"):
        return
    for name, group in groups.items():
        if name in obj.PropertiesList and obj.getGroupOfProperty(name) != group:
            obj.setGroupOfProperty(name, group)


def show(obj, shown, read_only=()):
    """``shown``: name -> bool for the properties managed here; the others are hidden
    or shown accordingly, and the ones in ``read_only`` stay read-only."""
    for name, visible in shown.items():
        if name in obj.PropertiesList:
            obj.setEditorMode(name, (0 if visible else 2) | (1 if name in read_only else 0))
