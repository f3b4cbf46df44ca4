//! Speed of forward kinematics, the Jacobian and both IK solvers on the
//! JAKA C5, each beside a baseline measured in the same run.
//!
//! Run: `cargo bench -p fieldtree-kinematics -- --warm-up-time 1 --measurement-time 3`

use std::hint::black_box;
use std::time::Instant;

use criterion::{Criterion, criterion_group};
use fieldtree_kinematics::analytical::C5Solver;
use fieldtree_kinematics::jaka_c5;
use fieldtree_kinematics::numerical::{NumericalIk, NumericalIkOptions};
use nalgebra::{Isometry3, Matrix4};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Craig's modified-DH matrix, written out: the naive baseline.
fn craig(alpha_prev: f64, a_prev: f64, theta: f64, d: f64) -> Matrix4<f64> {
    let (st, ct) = theta.sin_cos();
    let (sa, ca) = alpha_prev.sin_cos();
    Matrix4::new(
        ct,
        -st,
        0.0,
        a_prev, //
        st * ca,
        ct * ca,
        -sa,
        -sa * d, //
        st * sa,
        ct * sa,
        ca,
        ca * d, //
        0.0,
        0.0,
        0.0,
        1.0,
    )
}

/// All six link frames by a plain product of 4×4 matrices.
fn naive_fk(q: &[f64; 6], out: &mut [Matrix4<f64>; 6]) {
    let rows = jaka_c5::table4_rows();
    let mut t = Matrix4::identity();
    for i in 0..6 {
        t *= craig(rows[i].alpha, rows[i].a, q[i], rows[i].d);
        out[i] = t;
    }
}

fn configurations(n: usize, seed: u64) -> Vec<[f64; 6]> {
    let chain = jaka_c5::chain();
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    (0..n)
        .map(|_| chain.random_configuration(&mut rng).try_into().unwrap())
        .collect()
}

fn forward(c: &mut Criterion) {
    let chain = jaka_c5::chain();
    let urdf_chain = jaka_c5::urdf_chain().unwrap();
    let qs = configurations(256, 1);
    let mut frames = chain.new_frames();
    let mut group = c.benchmark_group("forward_kinematics_all_frames");
    let mut i = 0;
    group.bench_function("dh_chain", |b| {
        b.iter(|| {
            i = (i + 1) & 255;
            chain
                .forward_kinematics(black_box(&qs[i]), &mut frames)
                .unwrap();
            black_box(frames.links()[6]);
        })
    });
    group.bench_function("urdf_chain", |b| {
        b.iter(|| {
            i = (i + 1) & 255;
            urdf_chain
                .forward_kinematics(black_box(&qs[i]), &mut frames)
                .unwrap();
            black_box(frames.links()[6]);
        })
    });
    let mut naive = [Matrix4::identity(); 6];
    group.bench_function("naive_4x4_baseline", |b| {
        b.iter(|| {
            i = (i + 1) & 255;
            naive_fk(black_box(&qs[i]), &mut naive);
            black_box(naive[5]);
        })
    });
    group.finish();
    // One tip pose: the unit the IK figures are compared with.
    c.bench_function("tip_pose", |b| {
        b.iter(|| {
            i = (i + 1) & 255;
            black_box(chain.tip_pose(black_box(&qs[i])).unwrap());
        })
    });
    c.bench_function("jacobian_allocating", |b| {
        b.iter(|| {
            i = (i + 1) & 255;
            black_box(chain.jacobian(black_box(&qs[i])).unwrap());
        })
    });
    let mut jacobian = nalgebra::Matrix6xX::zeros(chain.dof());
    c.bench_function("jacobian_into_with_all_frames", |b| {
        b.iter(|| {
            i = (i + 1) & 255;
            chain
                .jacobian_into(black_box(&qs[i]), &mut frames, &mut jacobian)
                .unwrap();
            black_box(jacobian[(0, 0)]);
        })
    });
}

fn targets(n: usize, seed: u64) -> Vec<Isometry3<f64>> {
    let chain = jaka_c5::chain();
    configurations(n, seed)
        .iter()
        .map(|q| chain.tip_pose(q).unwrap())
        .collect()
}

fn inverse(c: &mut Criterion) {
    let chain = jaka_c5::chain();
    let solver = C5Solver::jaka_c5();
    let poses = targets(256, 2);
    let mut i = 0;
    c.bench_function("analytical_ik_all_branches", |b| {
        b.iter(|| {
            i = (i + 1) & 255;
            black_box(solver.solve(black_box(&poses[i])).unwrap());
        })
    });
    let starts = configurations(256, 3);
    let mut ik = NumericalIk::new(&chain, NumericalIkOptions::default());
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    c.bench_function("numerical_ik_pose_mean", |b| {
        b.iter(|| {
            i = (i + 1) & 255;
            // Unreachable-within-budget poses (about 0.1 %) count with their
            // full budget: that is what a caller pays.
            black_box(
                ik.solve(&chain, black_box(&poses[i]), &starts[i], &mut rng)
                    .ok(),
            );
        })
    });
}

/// Criterion reports the mean of a batch; the issue asks for the median of
/// single solves, so time 2000 individual solves and print the quantiles.
fn numerical_ik_distribution() {
    let chain = jaka_c5::chain();
    let poses = targets(2000, 5);
    let starts = configurations(2000, 6);
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let mut ik = NumericalIk::new(&chain, NumericalIkOptions::default());
    let mut times = Vec::with_capacity(poses.len());
    let mut failures = 0;
    for (pose, start) in poses.iter().zip(&starts) {
        let t = Instant::now();
        let result = ik.solve(&chain, pose, start, &mut rng);
        times.push(t.elapsed().as_secs_f64() * 1e6);
        failures += usize::from(result.is_err());
    }
    times.sort_by(f64::total_cmp);
    let q = |p: f64| times[((times.len() - 1) as f64 * p) as usize];
    println!(
        "numerical_ik_pose single solves: n = {}, median {:.1} µs, p90 {:.1} µs, p99 {:.1} µs, max {:.1} µs, not solved {}",
        times.len(),
        q(0.5),
        q(0.9),
        q(0.99),
        q(1.0),
        failures
    );
}

/// CPU time this thread has run, in nanoseconds, from the kernel's
/// scheduler statistics; `None` where `/proc` does not provide it.
fn thread_cpu_ns() -> Option<u64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    text.split_whitespace().next()?.parse().ok()
}

/// Per-call time of `f`, as this thread's CPU time over many calls. On the
/// shared 2-core machine wall-clock figures swing by 2× with the other
/// engineers' builds; CPU time leaves out the time the bench was not
/// running. The kernel updates the figure at scheduler ticks, so it is
/// read once around 400 000 calls (hundreds of milliseconds) and given as a
/// mean; the median wall time of 200 batches is printed beside it.
fn batch_quantiles(name: &str, mut f: impl FnMut()) {
    const BATCH: usize = 2000;
    const BATCHES: usize = 200;
    for _ in 0..BATCH * 5 {
        f();
    }
    let mut wall = Vec::with_capacity(BATCHES);
    let cpu_before = thread_cpu_ns();
    for _ in 0..BATCHES {
        let t = Instant::now();
        for _ in 0..BATCH {
            f();
        }
        wall.push(t.elapsed().as_secs_f64() * 1e9 / BATCH as f64);
    }
    let cpu = cpu_before
        .zip(thread_cpu_ns())
        .map(|(before, after)| (after - before) as f64 / (BATCH * BATCHES) as f64);
    wall.sort_by(f64::total_cmp);
    match cpu {
        Some(cpu) => println!(
            "{name}: CPU time per call {cpu:.0} ns (mean of {} calls); wall per call: batch min {:.0} ns, median {:.0} ns",
            BATCH * BATCHES,
            wall[0],
            wall[BATCHES / 2]
        ),
        None => println!(
            "{name}: wall per call median {:.0} ns (no CPU-time source)",
            wall[BATCHES / 2]
        ),
    }
}

/// The same operations as the criterion benches, timed by
/// [`batch_quantiles`].
fn uncontended_estimates() {
    let chain = jaka_c5::chain();
    let qs = configurations(256, 1);
    let poses = targets(256, 2);
    let solver = C5Solver::jaka_c5();
    let mut frames = chain.new_frames();
    let mut naive = [Matrix4::identity(); 6];
    let mut i = 0;
    batch_quantiles("forward_kinematics_all_frames/dh_chain", || {
        i = (i + 1) & 255;
        chain
            .forward_kinematics(black_box(&qs[i]), &mut frames)
            .unwrap();
        black_box(frames.links()[6]);
    });
    batch_quantiles("forward_kinematics_all_frames/naive_4x4_baseline", || {
        i = (i + 1) & 255;
        naive_fk(black_box(&qs[i]), &mut naive);
        black_box(naive[5]);
    });
    batch_quantiles("tip_pose", || {
        i = (i + 1) & 255;
        black_box(chain.tip_pose(black_box(&qs[i])).unwrap());
    });
    batch_quantiles("analytical_ik_all_branches", || {
        i = (i + 1) & 255;
        black_box(solver.solve(black_box(&poses[i])).unwrap());
    });
}

criterion_group!(benches, forward, inverse);

fn main() {
    // `cargo test --all-targets` runs this binary without `--bench` to
    // check that the benches work; the long custom timings are for
    // `cargo bench` only.
    if std::env::args().any(|arg| arg == "--bench") {
        uncontended_estimates();
        numerical_ik_distribution();
    }
    benches();
    Criterion::default().configure_from_args().final_summary();
}
