//! The action tableau (seed paper Table 1): the control increments an agent or a baseline
//! may choose between at each decision.

/// One action: increments of lateral stick, longitudinal stick, rudder pedal and throttle
/// (normalised control units; Table 1's 0.5% of full range is 0.01 of the stick's [−1, 1]
/// and 0.005 of the throttle's [0, 1]).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Action {
    pub d_lat: f32,
    pub d_long: f32,
    pub d_rp: f32,
    pub d_thr: f32,
}

/// The seed paper's Table 1: longitudinal stick ±, throttle ±, no-op.
pub fn table1(stick_step: f32, throttle_step: f32) -> Vec<Action> {
    let a = |d_long: f32, d_thr: f32| Action { d_lat: 0.0, d_long, d_rp: 0.0, d_thr };
    vec![a(stick_step, 0.0), a(-stick_step, 0.0), a(0.0, throttle_step), a(0.0, -throttle_step), a(0.0, 0.0)]
}

/// Table 1 plus lateral stick and rudder rows.
pub fn full(stick_step: f32, throttle_step: f32) -> Vec<Action> {
    let mut v = table1(stick_step, throttle_step);
    let no = v.pop().unwrap();
    v.push(Action { d_lat: stick_step, ..no });
    v.push(Action { d_lat: -stick_step, ..no });
    v.push(Action { d_rp: stick_step, ..no });
    v.push(Action { d_rp: -stick_step, ..no });
    v.push(no);
    v
}

/// Table 1 with a second, finer step: coarse stick ±, coarse throttle ±, stick ± and
/// throttle ± by `fine_fraction` of the coarse steps, no-op. With coarse steps a trimmed
/// state lies between two lattice points of the controls (on the X-31A-class at 10,000 ft
/// one throttle step of 0.025 moves the trimmed Mach by about 0.06, twelve times the capture
/// tolerance); the fine rows let a policy settle inside the tolerance without a limit cycle.
pub fn fine(stick_step: f32, throttle_step: f32, fine_fraction: f32) -> Vec<Action> {
    let mut v = table1(stick_step, throttle_step);
    let no = v.pop().unwrap();
    let (s, t) = (stick_step * fine_fraction, throttle_step * fine_fraction);
    v.push(Action { d_long: s, ..no });
    v.push(Action { d_long: -s, ..no });
    v.push(Action { d_thr: t, ..no });
    v.push(Action { d_thr: -t, ..no });
    v.push(no);
    v
}

/// Which tableau (`policy.tableau`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Tableau {
    /// The seed paper's five actions: longitudinal stick ±, throttle ±, no-op.
    Table1,
    /// Table 1 plus lateral stick ± and rudder ±.
    Full,
    /// Table 1 plus longitudinal stick ± and throttle ± by a finer step
    /// (`policy.fine_step_fraction` of the steps).
    Fine,
}

impl Tableau {
    /// The actions, with stick and throttle increments `stick_step` and `throttle_step`
    /// (normalised control units) and the fine rows' `fine_fraction` of them.
    pub fn actions(self, stick_step: f32, throttle_step: f32, fine_fraction: f32) -> Vec<Action> {
        match self {
            Tableau::Table1 => table1(stick_step, throttle_step),
            Tableau::Full => full(stick_step, throttle_step),
            Tableau::Fine => fine(stick_step, throttle_step, fine_fraction),
        }
    }
}

/// The index of the no-op in a tableau (all increments zero), if any.
pub fn noop_index(tableau: &[Action]) -> Option<usize> {
    tableau.iter().position(|a| a.d_lat == 0.0 && a.d_long == 0.0 && a.d_rp == 0.0 && a.d_thr == 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn table1_has_five_actions_with_a_noop_last() {
        let t = table1(0.01, 0.005);
        assert_eq!(t.len(), 5);
        assert_eq!(t[4], Action { d_lat: 0.0, d_long: 0.0, d_rp: 0.0, d_thr: 0.0 });
        assert_eq!(t[0].d_long, 0.01);
        assert_eq!(t[3].d_thr, -0.005);
    }

    #[test]
    fn the_fine_tableau_adds_tenth_steps_before_the_noop() {
        let t = Tableau::Fine.actions(0.05, 0.025, 0.1);
        assert_eq!(t.len(), 9);
        assert_eq!(&t[..4], &table1(0.05, 0.025)[..4]);
        assert!((t[4].d_long - 0.005).abs() < 1e-9 && t[4].d_thr == 0.0);
        assert!((t[5].d_long + 0.005).abs() < 1e-9);
        assert!((t[6].d_thr - 0.0025).abs() < 1e-9 && t[6].d_long == 0.0);
        assert!((t[7].d_thr + 0.0025).abs() < 1e-9);
        assert_eq!(noop_index(&t), Some(8));
    }
}
