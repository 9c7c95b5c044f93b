"""review_app: a browser-based 3D review tool for robot experience.

The core modules (episode, robot, kitchen, memory, narrate, explain, spatial,
voice) are pure libraries; only ``review_app.viewer.app`` imports viser.
"""

__all__ = ["__version__"]

__version__ = "0.1.0"
