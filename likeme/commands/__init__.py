"""Sub-commands of the likeme command line, one module each."""

__all__: list[str] = []
