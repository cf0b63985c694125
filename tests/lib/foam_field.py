"""Reading OpenFOAM field files in the command-line tests' Python checks."""


def foam_field(path):
    """The internal field of an ASCII OpenFOAM volScalarField (nonuniform list)."""
    import re
    text = path.read_text()
    body = text[text.index("internalField"):]
    count = int(re.search(r"List<scalar>\s*(\d+)", body).group(1))
    values = body[body.index("(") + 1:].split(None, count)[:count]
    return [float(v) for v in values]
