"""The exceptions groovers raises, all subclasses of :class:`GrooversError`.

=================  ==========================  ==============================================
class              also a                      raised when
=================  ==========================  ==============================================
GrooversError      Exception                   (the base; catch it to catch them all)
SceneError         ValueError                  a scene is invalid; the message starts with the
                                               field path, e.g. ``surface.paths[3].points[0]:``
NoAdapterError     RuntimeError                wgpu finds no adapter for the asked backend
RenderError        RuntimeError                the GPU fails while rendering or reading back
MissingAOVError    KeyError                    a frame is asked for an AOV it was not rendered
                                               with
=================  ==========================  ==============================================

:class:`AdapterWarning` (a ``RuntimeWarning``) says that ``backend="auto"`` fell back to OpenGL.

The first four come from the native module (``groovers._native``), so that errors raised in Rust
and in Python are the same classes.

Examples
--------
>>> import groovers
>>> try:
...     groovers.Scene.from_json('{"groovers_scene": 1, "colour": 1}')
... except groovers.GrooversError as e:
...     print(type(e).__name__, isinstance(e, ValueError))
SceneError True
"""

from __future__ import annotations

from groovers._native import GrooversError, NoAdapterError, RenderError, SceneError

__all__ = [
    "AdapterWarning",
    "GrooversError",
    "MissingAOVError",
    "NoAdapterError",
    "RenderError",
    "SceneError",
]


class AdapterWarning(RuntimeWarning):
    """``backend="auto"`` found no Vulkan, Metal or DX12 adapter and renders with OpenGL
    (slower, and more often a software rasteriser); the message names the adapter."""


class MissingAOVError(GrooversError, KeyError):
    """A :class:`~groovers.Frame` was asked for an AOV that was not rendered.

    The message names the AOV and how to ask for it, e.g.
    ``groovers.render(scene, aovs=("color", "depth"))``.
    """

    def __str__(self) -> str:
        # KeyError's own __str__ shows the repr of its argument (quotes and escapes); this is a
        # sentence.
        return str(self.args[0]) if self.args else ""
