"""The paper's repository's simulation set-up as study configurations (linkforge/bench/configs/): TOML files
merged over the controlled study's preset, so that the set-up is the only difference.

  paper-repository.toml            every choice at once, Bennett and planar (the repository has no spherical model)
  paper-repository-<choice>.toml   one choice alone, for each of CHOICES

Run one with `linkforge study --config <file>` (docs/study.md, "The repository's set-up").
"""

from __future__ import annotations

from pathlib import Path

CONFIG_DIR = Path(__file__).parent / "configs"
NAME = "paper-repository"
# the repository's choices, each also alone: the loop cut, its masses, its motor limits as hard clips, its
# +-0.8 m/s training commands, its reward scales
CHOICES = ("cut-chain", "masses", "limits", "commands", "rewards")
LIMBS = ("bennett", "planar")


def config_path(choice: str | None = None) -> Path:
    """The full set-up's file (choice None) or one choice's."""
    if choice is not None and choice not in CHOICES:
        raise ValueError(f"choice = {choice!r} is unknown: choose one of {', '.join(CHOICES)}")
    return CONFIG_DIR / (f"{NAME}.toml" if choice is None else f"{NAME}-{choice}.toml")
