"""The user interface: the only package that imports PySide6 (and rendercanvas's Qt widget).

How this layer works: `MainWindow` holds the `Viewport` (the canvas widget,
the fly camera and the frame loop) and dock panels; menu actions change the
viewport's `RenderSettings`. Drawing itself is the render package's job.
"""
