//! Criterion benchmark of the batched CPU executor: the F-16 (JSBSim package) trimmed at
//! 8,000 ft / Mach 0.6, 120 frames (1 s) per iteration, throughput in instance-frames.
//! Needs the JSBSim aircraft data (JSBSIM_ROOT or FTMA_PYTHON); skips without it.
//! `ftma bench fdm --jsbsim` measures JSBSim beside ftma in the same run.

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use ftma::fdm::cpu::{Batch, Mode};
use ftma::fdm::ic::{InitialCondition, Speed};
use ftma::fdm::start::{replicate, start_state, Start};
use std::sync::Arc;

fn trimmed(n: usize) -> Option<Batch> {
    let model = Arc::new(ftma::fdm::jsbsim::load("f16", None).ok()?);
    let state = start_state(&model, &Start::trimmed(InitialCondition::new(8000.0, Speed::Mach(0.6)))).ok()?;
    Some(replicate(model, &state, n))
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("fdm_cpu_f16");
    g.sample_size(10);
    for &(n, threads) in &[(64usize, 1usize), (1024, 1), (1024, 2)] {
        let Some(mut batch) = trimmed(n) else {
            eprintln!("fdm bench skipped: no JSBSim aircraft data (set JSBSIM_ROOT or FTMA_PYTHON)");
            return;
        };
        let pool = ftma::host::thread_pool(Some(threads)).expect("a thread pool");
        g.throughput(Throughput::Elements((n * 120) as u64));
        g.bench_with_input(BenchmarkId::new(format!("threads{threads}"), n), &n, |b, _| {
            b.iter(|| pool.install(|| batch.run(120, Mode::RUN)));
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
