"""What `linkforge train` shows while it trains: a live rich table per iteration, or with --quiet one line
every ten iterations, each with the iterations left and the time they will take."""

from __future__ import annotations

import math
import time

from linkforge.progress import duration, time_left


def num(v, fmt="{:.3g}"):
    return "-" if v is None or (isinstance(v, float) and math.isnan(v)) else fmt.format(v)


class TrainPanel:
    """`on_start` and `on_iteration` are runner.train's on_start and callback; `close` stops the live table."""

    def __init__(self, console, title: str, quiet: bool):
        self.console, self.title, self.quiet = console, title, quiet
        self.t0 = time.time()
        self.live = None
        self.first_it, self.first_t = 0, self.t0  # where and when this process's iterations began (env built)

    def left(self, st) -> str:
        return duration(time_left(self.first_it, st["iteration"], st["end"], time.time() - self.first_t))

    def table(self, st):
        from rich.table import Table

        t = Table(title=self.title, expand=False)
        for col in ("iter", "env steps/s", "mean reward", "ep length", "terrain lvl", "energy/ep (J)",
                    "unstable", "falls", "elapsed", "left"):
            t.add_column(col, justify="right")
        t.add_row(f"{st['iteration']}/{st['end']}", num(st.get("env_steps_per_s"), "{:.0f}"),
                  num(st.get("mean_reward")), num(st.get("mean_episode_length"), "{:.0f}"),
                  num(st.get("terrain_level"), "{:.2f}"), num(st.get("energy_J"), "{:.1f}"),
                  str(st.get("unstable_total", 0)), str(st.get("falls_total", 0)), f"{time.time() - self.t0:.0f} s",
                  self.left(st))
        return t

    def on_start(self, env, trainer, total):
        self.first_it, self.first_t = int(trainer.iteration), time.time()
        self.console.print(f"[bold]{env.num_envs}[/] robots, {env.num_actions} actions, {env.num_obs} observations, "
                           f"policy dt {env.dt:g} s, backend {env.cfg['env']['backend']}; iteration "
                           f"{trainer.iteration} of {total}")

    def on_iteration(self, st):
        if self.quiet:
            if st["iteration"] % 10 == 0 or st["iteration"] == st["end"]:
                self.console.print(
                    f"it {st['iteration']}/{st['end']}  {st['env_steps_per_s']:.0f} steps/s  reward "
                    f"{num(st.get('mean_reward'))}  len {num(st.get('mean_episode_length'), '{:.0f}')}  "
                    f"energy {num(st.get('energy_J'), '{:.1f}')} J  unstable {st['unstable_total']}  "
                    f"falls {st['falls_total']}  {time.time() - self.t0:.0f} s, {self.left(st)} left")
            return
        if self.live is None:
            from rich.live import Live

            self.live = Live(self.table(st), console=self.console, refresh_per_second=2)
            self.live.start()
        self.live.update(self.table(st))

    def close(self):
        if self.live is not None:
            self.live.stop()
