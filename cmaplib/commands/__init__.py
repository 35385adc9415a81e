"""The ``cmap`` commands, one module each, over the parser's shared parts (:mod:`.shared`).

:mod:`.simulate` records a stream; :mod:`.identify` identifies a world's map and reports its quality, and hands
a laser log to :mod:`.log`; :mod:`.evaluate` measures a saved map against a world; :mod:`.plan` plans on one;
:mod:`.export` writes one for other tools. :mod:`cmaplib.cli` puts them together as ``cmap``.
"""
