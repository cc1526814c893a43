"""`ksim://?world=…&seed=…`: the Khepera twin as a pyserial URL (options: see URL_OPTIONS)."""

from exmor.khepera.twin.port import TwinPort as Serial

__all__ = ["Serial"]
