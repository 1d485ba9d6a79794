"""`linkforge view`: the designer, the robot inspector and the policy replay in the browser (viser).

It sits on top of every layer and only calls them: the design mode re-solves and re-meshes a limb
as its controls move (kinematics, mesh), the robot mode poses a build's MuJoCo model with the loop
solver, and the replay mode steps the rl env with a trained policy. viser is imported lazily so
that `linkforge --help` works without the `view` extra.
"""

from linkforge.view.source import Source, ViewError, resolve

__all__ = ["Source", "ViewError", "resolve"]
