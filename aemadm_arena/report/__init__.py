"""Static result pages (``aemadm-arena report``, ``evaluate --out``, every ``reproduce``): leaderboards,
cross tables, curves, reports and match replays, each in one offline ``index.html``
(:mod:`aemadm_arena.report.page`)."""

from aemadm_arena.report.page import evaluation_page, replay_page, reproduction_page, tournament_page

__all__ = ["evaluation_page", "replay_page", "reproduction_page", "tournament_page"]
