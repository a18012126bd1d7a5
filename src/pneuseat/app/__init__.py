"""The design page: ``pneuseat app`` serves a page in the browser with sliders for the parameters that shape the
ride and the figures they give, recomputed after every change (docs/app.md).

:mod:`.controls` (the sliders), :mod:`.request` (a request checked), :mod:`.compute` (its answer, a pure
function), :mod:`.limits` (the bounds of one request), :mod:`.session` (a newer request cancels the older),
:mod:`.server` (the local web server) and ``static/`` (the page: HTML, CSS and its own small SVG plotting code).
"""
