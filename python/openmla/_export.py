"""Re-export of the extension's submodules as the package's modules."""


def export(module, namespace):
    """Copies the public names of `module` into `namespace`; returns them (for __all__)."""
    names = [n for n in dir(module) if not n.startswith("_")]
    for n in names:
        namespace[n] = getattr(module, n)
    return names
