"""Figures. Plotting is kept apart from computing: every function takes result objects or arrays
and returns a matplotlib :class:`~matplotlib.figure.Figure`.

Etiquette: figures are built as ``matplotlib.figure.Figure`` objects, never through pyplot's
global state, and the backend is never switched: the user's session is untouched. Every
function takes an optional ``ax``: one ``Axes`` for a one-panel figure, or a sequence of as
many ``Axes`` as the figure has panels; the figure returned is then the one those axes belong
to. matplotlib is imported here only.
"""

from ._canvas import save, save_bytes
from .control import control_front_figure
from .design import (
                     elasticity_heatmap,
                     exploration_pareto_figure,
                     main_effects_figure,
                     oat_figure,
                     pareto_figure,
                     schedule_figure,
                     sobol_figure,
)
from .identify import (
                       identification_figure,
                       identification_profiles_figure,
                       rig_comparison_figure,
)
from .paper import (
                     broken_at_switch,
                     fig4_figure,
                     fig4_panel,
                     fig5_figure,
                     fig7_figure,
                     fig8_figure,
                     mark_amplitude_switch,
                     optimum_figure,
                     power_vs_speed_figure,
                     random_road_cs_figure,
                     tire_damping_figure,
                     tire_fit_figure,
)
from .vehicle import (
                      classification_figure,
                      harmonic_figure,
                      profile_figure,
                      route_figure,
                      trip_figure,
)

__all__ = [
    "save",
    "save_bytes",
    "control_front_figure",
    "identification_figure",
    "identification_profiles_figure",
    "rig_comparison_figure",
    "harmonic_figure",
    "profile_figure",
    "classification_figure",
    "trip_figure",
    "route_figure",
    "main_effects_figure",
    "exploration_pareto_figure",
    "tire_damping_figure",
    "tire_fit_figure",
    "oat_figure",
    "elasticity_heatmap",
    "sobol_figure",
    "fig4_panel",
    "fig4_figure",
    "optimum_figure",
    "schedule_figure",
    "pareto_figure",
    "fig5_figure",
    "fig7_figure",
    "fig8_figure",
    "power_vs_speed_figure",
    "random_road_cs_figure",
    "mark_amplitude_switch",
    "broken_at_switch",
]
