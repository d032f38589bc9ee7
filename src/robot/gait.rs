//! The trot of a legged base: the trunk's small oscillations and the legs'
//! swing, as joint targets over time. The controller does not know it: it
//! moves the trunk as a planar base, and the gait only shakes the camera as a
//! real trot would.

/// Which joints trot and how (a description's `[gait]`).
#[derive(Debug, Clone, PartialEq)]
pub struct GaitSpec {
    /// Joints that move the trunk: height (slide z), roll and pitch (hinges),
    /// in that order; none where the model has no such joints.
    pub trunk_joints: Vec<String>,
    /// The legs' (hip, thigh, calf) joints: front left, front right, rear
    /// left, rear right (diagonal pairs FL+RR and FR+RL step together).
    pub legs: Vec<[String; 3]>,
    /// Standing (hip, thigh, calf) angles (rad).
    pub stand: [f64; 3],
    /// Trot frequency, Hz (one cycle: both diagonal pairs step once).
    pub frequency_hz: f64,
    /// Amplitude of the trunk's height oscillation (m), at twice the trot frequency.
    pub height_amplitude_m: f64,
    /// Amplitude of the trunk's roll (rad).
    pub roll_amplitude_rad: f64,
    /// Amplitude of the trunk's pitch (rad), at twice the trot frequency.
    pub pitch_amplitude_rad: f64,
    /// Thigh swing amplitude about the standing angle (rad).
    pub thigh_swing_rad: f64,
    /// Knee lift amplitude (rad): the calf bends this much more at the top of a swing.
    pub knee_lift_rad: f64,
    /// Base speed (m/s) from which the robot trots at full amplitude.
    pub full_trot_speed_m_s: f64,
    /// Base turn rate (rad/s) from which the robot trots at full amplitude.
    pub full_trot_turn_rad_s: f64,
    /// Fraction of the way to the commanded amplitude per control step (the
    /// trot eases in and out over about a second at 0.05 s steps).
    pub ease_per_step: f64,
}

impl GaitSpec {
    /// The trot's amplitude (0..1) for a base command (vx, vy, yaw rate).
    pub fn amplitude_for(&self, vx: f64, vy: f64, yaw_rate: f64) -> f64 {
        (vx.hypot(vy) / self.full_trot_speed_m_s + yaw_rate.abs() / self.full_trot_turn_rad_s).min(1.0)
    }

    /// The gait's joints in the order of [`GaitSpec::targets`]: trunk, then each leg's three.
    pub fn joints(&self) -> impl Iterator<Item = &str> {
        self.trunk_joints.iter().chain(self.legs.iter().flatten()).map(String::as_str)
    }

    /// Standing targets of [`GaitSpec::joints`].
    pub fn standing(&self) -> Vec<f64> {
        self.targets(0.0, 0.0)
    }

    /// Targets of [`GaitSpec::joints`] at simulated time `t` (s), trotting at
    /// amplitude `moving` (0: standing, 1: full trot).
    pub fn targets(&self, t: f64, moving: f64) -> Vec<f64> {
        let w = std::f64::consts::TAU * self.frequency_hz * t;
        let m = moving.clamp(0.0, 1.0);
        let trunk = [
            self.height_amplitude_m * m * (2.0 * w).sin(),
            self.roll_amplitude_rad * m * w.sin(),
            self.pitch_amplitude_rad * m * (2.0 * w + 0.5).sin(),
        ];
        let mut out: Vec<f64> = trunk[..self.trunk_joints.len().min(3)].to_vec();
        for leg in 0..self.legs.len() {
            // diagonal pairs FL+RR and FR+RL in anti-phase
            let phase = if leg == 0 || leg == 3 { w } else { w + std::f64::consts::PI };
            let swing = phase.sin();
            out.push(self.stand[0]);
            out.push(self.stand[1] + m * self.thigh_swing_rad * swing);
            out.push(self.stand[2] - m * self.knee_lift_rad * swing.max(0.0));
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gait() -> GaitSpec {
        GaitSpec {
            trunk_joints: vec!["z".into(), "roll".into(), "pitch".into()],
            legs: ["FL", "FR", "RL", "RR"].iter().map(|l| [0, 1, 2].map(|k| format!("{l}{k}"))).collect(),
            stand: [0.0, 0.854, -1.708],
            frequency_hz: 2.0,
            height_amplitude_m: 0.012,
            roll_amplitude_rad: 0.025,
            pitch_amplitude_rad: 0.015,
            thigh_swing_rad: 0.15,
            knee_lift_rad: 0.35,
            full_trot_speed_m_s: 0.02,
            full_trot_turn_rad_s: 0.05,
            ease_per_step: 0.2,
        }
    }

    #[test]
    fn standing_is_the_stand_pose_and_diagonal_legs_swing_together() {
        let g = gait();
        assert_eq!(g.joints().count(), 15);
        let s = g.standing();
        assert_eq!(&s[..3], &[0.0, 0.0, 0.0]);
        for leg in 0..4 {
            assert_eq!(&s[3 + 3 * leg..6 + 3 * leg], &g.stand);
        }
        // a quarter period in: FL and RR at the top of their swing, FR and RL at the bottom
        let t = 0.25 / g.frequency_hz;
        let q = g.targets(t, 1.0);
        let thigh = |leg: usize| q[3 + 3 * leg + 1] - g.stand[1];
        assert!((thigh(0) - g.thigh_swing_rad).abs() < 1e-12 && (thigh(3) - g.thigh_swing_rad).abs() < 1e-12);
        assert!((thigh(1) + g.thigh_swing_rad).abs() < 1e-12 && (thigh(2) + g.thigh_swing_rad).abs() < 1e-12);
        assert!((q[3 + 2] - (g.stand[2] - g.knee_lift_rad)).abs() < 1e-12, "the swinging knee lifts");
        assert_eq!(q[3 + 3 + 2], g.stand[2], "the stance knee does not");
    }
}
