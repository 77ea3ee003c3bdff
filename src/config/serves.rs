//! Whether a trained policy can fly under another configuration (`ftma eval --set` and
//! `--config`): other starts, trial lengths, limits, evaluation starts and aircraft are
//! allowed; anything that changes what the network's inputs and outputs mean is refused by
//! name: the observation's ranges, the action tableau and its steps, the decision rate, the
//! network, and (unless the policy's inputs include the errors to the targets or the
//! targets) the targets.

use super::train_config::TrainConfig;
use crate::error::Error;

/// Checks that a policy trained under `trained` can serve `asked`; the error names the first
/// key that it cannot.
pub fn policy_serves(trained: &TrainConfig, asked: &TrainConfig) -> Result<(), Error> {
    let refuse = |key: &str, why: String| Err(Error::invalid(key, why));
    let (t, a) = (&trained.task, &asked.task);
    let sees_targets = trained.observation.sees_targets();
    if !sees_targets && (t.target_altitude_ft != a.target_altitude_ft || t.target_mach != a.target_mach) {
        let key = if t.target_altitude_ft != a.target_altitude_ft { "task.target_altitude_ft" } else { "task.target_mach" };
        return refuse(
            key,
            format!(
                "the policy was trained for {} ft, Mach {} and observes absolute altitude and Mach, so it cannot fly to {} ft, Mach {}",
                t.target_altitude_ft, t.target_mach, a.target_altitude_ft, a.target_mach
            ),
        );
    }
    if t.decision_hz != a.decision_hz {
        return refuse(
            "task.decision_hz",
            format!("the policy decides at {} Hz; its actions mean other control rates at {} Hz", t.decision_hz, a.decision_hz),
        );
    }
    if trained.observation.inputs != asked.observation.inputs {
        return refuse("observation.inputs", "the network's inputs are the trained ones, in their order".into());
    }
    if trained.observation != asked.observation {
        return refuse(
            "observation.ranges",
            "the policy's inputs were scaled by the trained ranges; other ranges feed it other numbers".into(),
        );
    }
    let (tp, ap) = (&trained.policy, &asked.policy);
    let fine_differs = tp.tableau == crate::task::actions::Tableau::Fine && tp.fine_step_fraction != ap.fine_step_fraction;
    if tp.tableau != ap.tableau || tp.stick_step != ap.stick_step || tp.throttle_step != ap.throttle_step || fine_differs {
        let key = if tp.tableau != ap.tableau {
            "policy.tableau"
        } else if tp.stick_step != ap.stick_step {
            "policy.stick_step"
        } else if tp.throttle_step != ap.throttle_step {
            "policy.throttle_step"
        } else {
            "policy.fine_step_fraction"
        };
        return refuse(key, "the policy's outputs are the trained tableau's actions; another tableau gives them other meanings".into());
    }
    if trained.network != asked.network {
        return refuse("network", "the network's shape and settings are the checkpoint's own".into());
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn key(r: Result<(), Error>) -> String {
        match r {
            Err(Error::InvalidValue { key, .. }) => key,
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn starts_lengths_and_aircraft_are_served_targets_and_tableaus_are_not() {
        let t = TrainConfig::default();
        let mut a = t.clone();
        a.task.start_altitude_ft = 6000.0;
        a.task.trial_seconds = 200.0;
        a.aircraft.name = "f16".into();
        a.eval.perturbed = 9;
        assert!(policy_serves(&t, &a).is_ok());
        let mut b = t.clone();
        b.task.target_mach = 0.7;
        assert_eq!(key(policy_serves(&t, &b)), "task.target_mach");
        let mut c = t.clone();
        c.policy.stick_step = 0.02;
        assert_eq!(key(policy_serves(&t, &c)), "policy.stick_step");
        let mut d = t.clone();
        d.task.decision_hz = 2.0;
        assert_eq!(key(policy_serves(&t, &d)), "task.decision_hz");
        let mut e = t.clone();
        e.observation.ranges.insert("h_ft".into(), [0.0, 1.0]);
        assert_eq!(key(policy_serves(&t, &e)), "observation.ranges");
    }
}
