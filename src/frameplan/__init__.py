"""frameplan: from a service robot's instructions to frame semantics to executable plans.

FrameNet data, Berkeley FrameNet Project, ICSI (CC BY 3.0).
"""

__version__ = "0.1.0"
