"""The oracle keeper's vectorised reaction, where the exact responses first needed it; it now
lives in :mod:`penaltyzoo.play.oracle_reaction`, where the batched players use it too."""

from penaltyzoo.play.oracle_reaction import OracleReaction

__all__ = ["OracleReaction"]
