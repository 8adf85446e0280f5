"""The ground floor: files that are never half-written, the append-only log with its
locks, the exception family, optional extras, stable seeds and two fast numpy steps.

Nothing here knows about robots, domains or probabilities; every other folder of
likeme may import it, and it imports only the standard library and numpy (never
another likeme folder).
"""
