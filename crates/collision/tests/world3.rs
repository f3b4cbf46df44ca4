//! 3-D world queries: boxes and convex hulls.

use fieldtree_collision::{Clearance, MotionValidity, PointValidity, World3, WorldSpec3};

fn world() -> World3 {
    toml::from_str::<WorldSpec3>(
        r#"
        bounds = { min = [-1.0, -1.0, 0.0], max = [1.0, 1.0, 1.0] }
        [[obstacles]]
        shape = "oriented_box"
        center = [0.4, 0.0, 0.3]
        size = [0.1, 0.6, 0.6]
        rpy_deg = [0.0, 0.0, 45.0]
        [[obstacles]]
        shape = "convex_hull"
        points = [[-0.5, -0.5, 0.0], [-0.3, -0.5, 0.0], [-0.4, -0.3, 0.0], [-0.4, -0.4, 0.4]]
        "#,
    )
    .unwrap()
    .build()
    .unwrap()
}

#[test]
fn segments_through_and_past_a_rotated_box() {
    let w = world();
    assert!(!w.point_valid(&[0.4, 0.0, 0.3]));
    assert!(!w.motion_valid(&[0.0, 0.0, 0.3], &[0.8, 0.0, 0.3]));
    assert!(w.motion_valid(&[0.0, 0.0, 0.7], &[0.8, 0.0, 0.7]));
    // Turned 45° about z, the 0.1-thick slab meets the x axis through its
    // centre at 0.05 / cos 45° = 0.0707 from the centre.
    let half_width = 0.05 / std::f64::consts::FRAC_1_SQRT_2;
    assert!(!w.point_valid(&[0.4 + half_width - 1e-6, 0.0, 0.3]));
    assert!(w.point_valid(&[0.4 + half_width + 1e-6, 0.0, 0.3]));
    // A segment wholly inside is in collision even though it never crosses a face.
    assert!(!w.motion_valid(&[0.4, 0.0, 0.2], &[0.4, 0.0, 0.4]));
}

#[test]
fn hull_clearance_and_segment_distance() {
    let w = world();
    assert!(!w.point_valid(&[-0.4, -0.4, 0.1]));
    let c = w.clearance(&[-0.4, -0.4, 0.6]);
    assert!((c - 0.2).abs() < 1e-9, "{c}");
    let s = w.motion_clearance(&[-0.9, -0.4, 0.6], &[0.0, -0.4, 0.6]);
    assert!((s - 0.2).abs() < 1e-9, "{s}");
    assert_eq!(
        w.motion_clearance(&[-0.9, -0.4, 0.1], &[0.0, -0.4, 0.1]),
        0.0
    );
}

#[test]
fn coplanar_hull_is_rejected() {
    let e = toml::from_str::<WorldSpec3>(
        r#"
        bounds = { min = [0.0, 0.0, 0.0], max = [1.0, 1.0, 1.0] }
        [[obstacles]]
        shape = "convex_hull"
        points = [[0.1, 0.1, 0.5], [0.9, 0.1, 0.5], [0.5, 0.9, 0.5], [0.4, 0.4, 0.5]]
        "#,
    )
    .unwrap()
    .build()
    .unwrap_err();
    assert_eq!(e.field, "obstacles[0].points");
}
