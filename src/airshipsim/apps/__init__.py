"""Applications on top of the library: the command line (``cli``), the browser GUI (``gui``) and
the Gymnasium environments (``gym``).
"""
