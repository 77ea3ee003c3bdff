//! An instance computes the same (bit for bit) in a compacted batch as in the batch it came
//! from: the trainer relies on it when it moves unfinished flights into a smaller batch.

use ftma::fdm::cpu::{Batch, Mode};
use std::sync::Arc;

fn x31a(n: usize) -> Batch {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/configs/aircraft/x31a/x31a.xml");
    let model = ftma::fdm::jsbsim::load(path, None).unwrap_or_else(|e| panic!("{e}"));
    let mut b = Batch::new(Arc::new(model), n);
    for i in 0..n {
        let ic = ftma::fdm::ic::InitialCondition::new(8000.0 + 100.0 * i as f32, ftma::fdm::ic::Speed::Mach(0.6));
        ftma::fdm::ic::apply(&mut b, i, &ic);
    }
    ftma::fdm::ic::set_running(&mut b);
    b
}

#[test]
fn compacted_lanes_fly_bit_for_bit_as_before() {
    for n in [2usize, 5, 8, 70] {
        let mut whole = x31a(n);
        let elevator = whole.model.slot("fcs/elevator-cmd-norm").unwrap();
        for i in 0..n {
            whole.set(elevator, i, -0.02 * (i % 3) as f32);
        }
        whole.run(60, Mode::RUN);
        let keep: Vec<usize> = (0..n).filter(|i| i % 2 == 1).collect();
        let mut small = whole.compacted(&keep, n % 2 == 0);
        whole.run(240, Mode::RUN);
        small.run(240, Mode::RUN);
        for (j, &i) in keep.iter().enumerate() {
            let (a, b) = (whole.lane_state(i), small.lane_state(j));
            let differ: Vec<usize> = (0..a.len()).filter(|&s| a[s].to_bits() != b[s].to_bits()).collect();
            assert!(
                differ.is_empty(),
                "n {n}: instance {i} (lane {j} compacted) differs in {} slots, first {:?}",
                differ.len(),
                differ.first()
            );
        }
    }
}

/// A trial flown by four agents in one batch (which compacts as flights end) gives each
/// agent the episode it flies alone.
#[test]
fn a_packed_trial_flies_each_agent_as_alone() {
    use ftma::backend::{cpu, Flights};
    use ftma::config::TrainConfig;
    use ftma::train::agent::pilots;
    use ftma::train::{Agent, Setup};
    let smoke = include_str!("../../configs/smoke.toml");
    let cfg = TrainConfig::resolve(Some(("configs/smoke.toml", smoke)), &["agents=4".into(), "backend=cpu".into()]).unwrap();
    let setup = Setup::new(cfg).unwrap();
    let agents: Vec<Agent> = (0..4).map(|i| Agent::new(i, &setup)).collect();
    for trial in 0..3 {
        let together = cpu::fly(&setup.world, &pilots(&agents, false, trial), &Flights::one_each(4));
        let lengths: Vec<usize> = together.iter().map(|e| e.steps.len()).collect();
        for a in 0..4 {
            let alone = cpu::fly(&setup.world, &pilots(&agents[a..a + 1], false, trial), &Flights::one_each(1));
            let first = together[a].steps.iter().zip(&alone[0].steps).position(|(p, q)| p != q);
            assert!(together[a] == alone[0], "trial {trial}, agent {a} (lengths {lengths:?}): first differing step {first:?}");
        }
    }
}
