"""Static result pages (``aemadm-arena report``, ``evaluate --out``): leaderboards, cross tables, curves and
match replays in one offline ``index.html`` (:mod:`aemadm_arena.report.page`)."""

from aemadm_arena.report.page import evaluation_page, replay_page, tournament_page

__all__ = ["evaluation_page", "replay_page", "tournament_page"]
