//! Wall time by stage, in one place: each stage's work runs through
//! [`StageTimer::time`] (rapier's `counters` and Clarabel's `timers` are the model).

use serde::Serialize;

/// The stages an episode's wall time is split into.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// Rendering depth images.
    Render,
    /// Tracing frames (and handing them to the map thread).
    Integrate,
    /// The method's planning (the paper's T_comp).
    Plan,
    /// Choosing the NBV.
    Nbv,
    /// Coverage and entropy after each step.
    Metrics,
    /// Solving the controller's QP.
    Control,
}

impl Stage {
    const COUNT: usize = 6;

    fn index(self) -> usize {
        self as usize
    }
}

/// Accumulated wall time per stage (s).
#[derive(Debug, Clone, Default)]
pub struct StageTimer {
    totals: [f64; Stage::COUNT],
}

impl StageTimer {
    /// Runs `f`, adding its wall time to `stage`.
    pub fn time<T>(&mut self, stage: Stage, f: impl FnOnce() -> T) -> T {
        self.timed(stage, f).0
    }

    /// As [`StageTimer::time`], also returning the seconds it took.
    pub fn timed<T>(&mut self, stage: Stage, f: impl FnOnce() -> T) -> (T, f64) {
        let t = std::time::Instant::now();
        let out = f();
        let s = t.elapsed().as_secs_f64();
        self.add(stage, s);
        (out, s)
    }

    /// Adds time measured elsewhere (the QP's own solve time, a method's T_comp).
    pub fn add(&mut self, stage: Stage, seconds: f64) {
        self.totals[stage.index()] += seconds;
    }

    /// Total seconds of `stage` so far.
    pub fn get(&self, stage: Stage) -> f64 {
        self.totals[stage.index()]
    }
}

/// Wall time by stage (seconds), for the speed report.
#[derive(Debug, Clone, Copy, Default, Serialize)]
pub struct WallBreakdown {
    /// Rendering depth images (s).
    pub render_s: f64,
    /// Making frames' clouds and handing them to the map thread (waits for it
    /// excluded); without the map thread, tracing and applying them too.
    pub integrate_s: f64,
    /// Waiting for the map thread (it traces frames and applies them to the
    /// OctoMap meanwhile).
    pub map_wait_s: f64,
    /// The methods' planning, T_comp (s).
    pub plan_s: f64,
    /// Choosing NBVs (s).
    pub nbv_s: f64,
    /// Metrics after each step (s).
    pub metrics_s: f64,
    /// Solving the controller's QPs (s).
    pub control_s: f64,
    /// Everything else (s): physics, setup (the ground truth's reference scan too), writing results.
    pub physics_and_rest_s: f64,
}

impl WallBreakdown {
    /// The breakdown of `wall_s`: `send_wait_s` of the integration time was
    /// spent waiting for the map thread, `map_wait_s` in all; the rest is physics.
    pub fn new(t: &StageTimer, wall_s: f64, send_wait_s: f64, map_wait_s: f64) -> Self {
        let mut b = Self {
            render_s: t.get(Stage::Render),
            integrate_s: (t.get(Stage::Integrate) - send_wait_s).max(0.0),
            map_wait_s,
            plan_s: t.get(Stage::Plan),
            nbv_s: t.get(Stage::Nbv),
            metrics_s: t.get(Stage::Metrics),
            control_s: t.get(Stage::Control),
            physics_and_rest_s: 0.0,
        };
        let staged = b.render_s + b.integrate_s + b.map_wait_s + b.plan_s + b.nbv_s + b.metrics_s + b.control_s;
        b.physics_and_rest_s = (wall_s - staged).max(0.0);
        b
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stages_accumulate_separately_and_the_rest_is_what_is_left() {
        let mut t = StageTimer::default();
        t.add(Stage::Render, 1.0);
        t.add(Stage::Render, 0.5);
        t.add(Stage::Integrate, 2.0);
        t.add(Stage::Control, 0.25);
        assert_eq!(t.time(Stage::Nbv, || 7), 7);
        assert_eq!(t.get(Stage::Render), 1.5);
        let b = WallBreakdown::new(&t, 10.0, 0.5, 1.0);
        assert_eq!(b.integrate_s, 1.5);
        assert!(b.nbv_s >= 0.0 && b.nbv_s < 0.1);
        assert!((b.physics_and_rest_s - (10.0 - 1.5 - 1.5 - 1.0 - 0.25 - b.nbv_s)).abs() < 1e-12);
        // more staged time than wall time leaves no negative rest
        assert_eq!(WallBreakdown::new(&t, 1.0, 0.0, 0.0).physics_and_rest_s, 0.0);
    }
}
