"""A leaf library over trial records, used by any layer: statistics, side-bias tables, game
theory and the report kit.  It imports only :mod:`penaltyzoo.core`."""
