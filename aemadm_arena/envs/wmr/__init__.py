"""Wheeled-mobile-robot visual servoing: the model (:mod:`.model`), the hardware seam and the simulated
plants (:mod:`.plant`), the Gymnasium env (:mod:`.env`) and its drawing (:mod:`.render`)."""

from aemadm_arena.envs.wmr.env import DEFAULT_BETAS, WMRServoEnv
from aemadm_arena.envs.wmr.plant import NominalPlant, Perturbations, PerturbedPlant, Plant

__all__ = ["DEFAULT_BETAS", "NominalPlant", "Perturbations", "PerturbedPlant", "Plant", "WMRServoEnv"]
