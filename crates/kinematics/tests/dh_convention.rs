//! Which DH convention Table 4 is written in, and that both conventions are
//! implemented as their textbook matrices.

use std::f64::consts::{FRAC_PI_2, PI};

use fieldtree_kinematics::{Chain, DhConvention, DhRow, JointLimit, jaka_c5};
use nalgebra::{Matrix4, Point3, Vector3};
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// A joint axis as a line in the base frame.
struct AxisLine {
    point: Point3<f64>,
    direction: Vector3<f64>,
}

/// Joint axes of a DH chain at `q`, read from the frames the chain computes.
fn axis_lines(chain: &Chain, q: &[f64]) -> Vec<AxisLine> {
    let mut frames = chain.new_frames();
    chain.forward_kinematics(q, &mut frames).unwrap();
    chain
        .joints()
        .iter()
        .zip(frames.joints())
        .map(|(joint, frame)| AxisLine {
            point: Point3::from(frame.translation.vector),
            direction: frame.rotation * joint.axis.into_inner(),
        })
        .collect()
}

/// Distance between two parallel lines.
fn parallel_distance(a: &AxisLine, b: &AxisLine) -> f64 {
    let d = b.point - a.point;
    (d - a.direction * d.dot(&a.direction)).norm()
}

fn parallel(a: &AxisLine, b: &AxisLine) -> bool {
    a.direction.cross(&b.direction).norm() < 1e-12
}

fn perpendicular(a: &AxisLine, b: &AxisLine) -> bool {
    a.direction.dot(&b.direction).abs() < 1e-12
}

fn random_q(rng: &mut ChaCha8Rng) -> [f64; 6] {
    std::array::from_fn(|_| rng.random_range(-PI..PI))
}

/// The real C5 (JAKA: upper arm about 430 mm, forearm about 369 mm, joints
/// 2–4 parallel, joint 1 vertical and perpendicular to joint 2). Read as
/// modified DH, Table 4 has exactly that geometry at every configuration.
#[test]
fn table4_is_modified_dh() {
    let chain = jaka_c5::table4_chain(DhConvention::Modified).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    for _ in 0..200 {
        let q = random_q(&mut rng);
        let axes = axis_lines(&chain, &q);
        assert!(
            (axes[0].direction - Vector3::z()).norm() < 1e-12,
            "joint 1 is vertical"
        );
        assert!(perpendicular(&axes[0], &axes[1]), "joint 1 ⟂ joint 2");
        assert!(
            parallel(&axes[1], &axes[2]) && parallel(&axes[2], &axes[3]),
            "joints 2–4 parallel"
        );
        assert!(
            (parallel_distance(&axes[1], &axes[2]) - 0.43083).abs() < 1e-12,
            "upper arm 430.83 mm"
        );
        assert!(
            (parallel_distance(&axes[2], &axes[3]) - 0.36895).abs() < 1e-12,
            "forearm 368.95 mm"
        );
        assert!(perpendicular(&axes[3], &axes[4]), "joint 4 ⟂ joint 5");
        assert!(perpendicular(&axes[4], &axes[5]), "joint 5 ⟂ joint 6");
        // The frame-5 origin lies on both the joint 5 and the joint 6 axis
        // (they intersect, as on a UR-like wrist), and the flange sits d6
        // along joint 6 from there.
        let wrist = &axes[4];
        let off_axis6 = wrist.point - axes[5].point;
        assert!((off_axis6 - axes[5].direction * off_axis6.dot(&axes[5].direction)).norm() < 1e-12);
        let flange = chain.tip_pose(&q).unwrap();
        let along = (flange.translation.vector - wrist.point.coords).dot(&axes[5].direction);
        assert!((along - 0.10666).abs() < 1e-12);
    }
}

/// Read as the standard matrix of eq. 17, the same table gives an arm with
/// joint 2 parallel to joint 1 and the 430.83 mm link between joints 3 and 4:
/// not the C5.
#[test]
fn table4_read_as_standard_dh_is_not_the_c5() {
    let chain = jaka_c5::table4_chain(DhConvention::Standard).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for _ in 0..200 {
        let q = random_q(&mut rng);
        let axes = axis_lines(&chain, &q);
        // α1 = 0 in the standard reading makes joints 1 and 2 parallel.
        assert!(parallel(&axes[0], &axes[1]));
        // α2 = π/2 makes joint 3 perpendicular to joint 2, so 2–4 are not parallel.
        assert!(perpendicular(&axes[1], &axes[2]));
        // The parallel group is 3–5 instead, and the 430.83 mm link lies
        // between joints 3 and 4, the 368.95 mm one between 4 and 5.
        assert!(parallel(&axes[2], &axes[3]) && parallel(&axes[3], &axes[4]));
        assert!((parallel_distance(&axes[2], &axes[3]) - 0.43083).abs() < 1e-12);
        assert!((parallel_distance(&axes[3], &axes[4]) - 0.36895).abs() < 1e-12);
    }
}

fn rows_from(params: &[(f64, f64, f64, f64)]) -> Vec<DhRow> {
    params
        .iter()
        .map(|&(a, alpha, d, offset)| DhRow {
            theta_offset: offset,
            ..DhRow::revolute(a, alpha, d, JointLimit::UNLIMITED)
        })
        .collect()
}

/// Eq. 17 of the paper, element by element.
fn eq17(theta: f64, d: f64, a: f64, alpha: f64) -> Matrix4<f64> {
    let (st, ct) = theta.sin_cos();
    let (sa, ca) = alpha.sin_cos();
    Matrix4::new(
        ct,
        -st * ca,
        st * sa,
        a * ct, //
        st,
        ct * ca,
        -ct * sa,
        a * st, //
        0.0,
        sa,
        ca,
        d, //
        0.0,
        0.0,
        0.0,
        1.0,
    )
}

/// Craig's modified DH matrix, element by element.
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

/// Both conventions against their literal matrices (the naive 4×4 product
/// FK), for a table with non-zero entries in every column, every link frame.
#[test]
fn both_conventions_match_their_textbook_matrices() {
    let params = [
        (0.05, FRAC_PI_2, 0.3, 0.1),
        (0.4, 0.2, -0.05, -0.3),
        (0.35, -FRAC_PI_2, 0.02, 0.0),
        (0.0, 1.0, 0.25, 0.7),
        (0.01, -0.4, 0.1, 0.0),
    ];
    let rows = rows_from(&params);
    let standard = Chain::from_dh("s", DhConvention::Standard, &rows).unwrap();
    let modified = Chain::from_dh("m", DhConvention::Modified, &rows).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(6);
    let mut frames = standard.new_frames();
    for _ in 0..500 {
        let q: Vec<f64> = (0..params.len())
            .map(|_| rng.random_range(-PI..PI))
            .collect();
        let mut expected_standard = Matrix4::identity();
        let mut expected_modified = Matrix4::identity();
        standard.forward_kinematics(&q, &mut frames).unwrap();
        let standard_links = frames.links().to_vec();
        modified.forward_kinematics(&q, &mut frames).unwrap();
        for (i, &(a, alpha, d, offset)) in params.iter().enumerate() {
            expected_standard *= eq17(q[i] + offset, d, a, alpha);
            expected_modified *= craig(alpha, a, q[i] + offset, d);
            let got_s = standard_links[i + 1].to_homogeneous();
            let got_m = frames.links()[i + 1].to_homogeneous();
            assert!(
                (got_s - expected_standard).abs().max() < 1e-12,
                "standard frame {}",
                i + 1
            );
            assert!(
                (got_m - expected_modified).abs().max() < 1e-12,
                "modified frame {}",
                i + 1
            );
        }
    }
}

#[test]
fn non_finite_dh_parameter_is_named() {
    let mut rows = jaka_c5::table4_rows();
    rows[3].d = f64::NAN;
    let error = Chain::from_dh("bad", DhConvention::Modified, &rows).unwrap_err();
    let message = error.to_string();
    assert!(
        message.contains("DH row 4") && message.contains("d") && message.contains("NaN"),
        "{message}"
    );
}
