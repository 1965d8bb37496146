"""A leaf library over trial records, used by any layer: statistics (``stats``), the tables
(``tables`` re-exports ``grouping``, ``rates``, ``side_test``, ``kickers`` and ``verdicts``),
game theory (``gametheory``), the report kit (``report_kit``: blocks, rendering and the one
set of formatters), figures and the run report.  It imports only :mod:`penaltyzoo.core`."""
