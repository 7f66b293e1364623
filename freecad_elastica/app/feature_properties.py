"""Adding a feature's properties only where missing (older documents gain new ones)."""


def add_missing_properties(obj, inputs, results, defaults, enumerations=None):
    """Inputs (type, name, tooltip, option) under "Elastica", read-only results under "Result".

    ``defaults`` maps an option name to its default value; ``enumerations``
    maps a property name to (choices, option name) for enumeration properties.
    """
    enumerations = enumerations or {}
    for typ, name, tip, opt in inputs:
        if name in obj.PropertiesList:
            continue
        obj.addProperty(typ, name, "Elastica", tip)
        if name in enumerations:
            choices, key = enumerations[name]
            setattr(obj, name, list(choices))
            setattr(obj, name, defaults[key])
        elif opt:
            setattr(obj, name, defaults[opt])
    for typ, name, tip in results:
        if name not in obj.PropertiesList:
            obj.addProperty(typ, name, "Result", tip)
        obj.setEditorMode(name, 1)
